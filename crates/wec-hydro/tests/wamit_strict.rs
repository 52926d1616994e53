//! The WAMIT reader's strictness on damaged RM3 files (issue 11, reproducer 3): each damage
//! is an error naming the file and the line, never a silently different answer.

use std::fs;
use std::path::{Path, PathBuf};

use wec_hydro::wamit::read_wamit;
use wec_hydro::HydroError;

fn rm3_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/rm3")
}

/// A private copy of the RM3 files with `edit` applied to the file with extension `ext`.
fn damaged(tag: &str, ext: &str, edit: impl FnOnce(String) -> String) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wec-wamit-strict-{tag}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    for e in fs::read_dir(rm3_dir()).unwrap() {
        let e = e.unwrap();
        fs::copy(e.path(), d.join(e.file_name())).unwrap();
    }
    let p = d.join(format!("rm3.{ext}"));
    let text = fs::read_to_string(&p).unwrap();
    fs::write(&p, edit(text)).unwrap();
    d.join("rm3")
}

fn error_of(prefix: &Path) -> String {
    let e: HydroError = read_wamit(prefix).expect_err("damaged data must be refused");
    let s = e.to_string();
    fs::remove_dir_all(prefix.parent().unwrap()).unwrap();
    s
}

/// Lines of `text` with line `k` (1-based) removed or repeated.
fn drop_line(text: &str, k: usize) -> String {
    let mut out: Vec<&str> = text.lines().collect();
    out.remove(k - 1);
    out.join("\n") + "\n"
}

fn repeat_line(text: &str, k: usize) -> String {
    let mut out: Vec<&str> = text.lines().collect();
    let l = out[k - 1];
    out.insert(k, l);
    out.join("\n") + "\n"
}

#[test]
fn the_undamaged_files_read() {
    let d = read_wamit(&rm3_dir().join("rm3")).unwrap();
    assert_eq!(d.n(), 12);
    assert!(d.hydrostatic_stiffness[(2, 2)] > 0.0);
}

#[test]
fn truncated_hst_is_refused() {
    // The reproducer: the first 411 bytes of rm3.hst (heave stiffness became 0).
    let p = damaged("hst411", "hst", |t| t[..411].to_string());
    let e = error_of(&p);
    assert!(e.contains("rm3.hst:") && e.contains("truncated"), "{e}");
}

#[test]
fn number_cut_mid_token_is_refused() {
    // `-3.888588E-08` cut to `-3.88858` at the end of the file.
    let p = damaged("cut", "1", |t| {
        let mut t = t.trim_end().to_string();
        let cut = t.rfind('E').expect("an exponent on the last line");
        t.truncate(cut - 1);
        t
    });
    let e = error_of(&p);
    assert!(e.contains("rm3.1:37729") && e.contains("truncated"), "{e}");
}

#[test]
fn dropped_and_duplicated_rows_are_refused() {
    let e = error_of(&damaged("drop1", "1", |t| drop_line(&t, 1000)));
    assert!(e.contains("rm3.1:") && e.contains("has no row for"), "{e}");
    let e = error_of(&damaged("dup1", "1", |t| repeat_line(&t, 1000)));
    assert!(
        e.contains("rm3.1:1001") && e.contains("duplicated row") && e.contains("line 1000"),
        "{e}"
    );
    let e = error_of(&damaged("drop3", "3", |t| drop_line(&t, 500)));
    assert!(
        e.contains("rm3.3:") && e.contains("has no row for mode I"),
        "{e}"
    );
    let e = error_of(&damaged("dup3", "3", |t| repeat_line(&t, 500)));
    assert!(
        e.contains("rm3.3:501") && e.contains("duplicated row"),
        "{e}"
    );
    let e = error_of(&damaged("drophst", "hst", |t| drop_line(&t, 40)));
    assert!(
        e.contains("rm3.hst:") && e.contains("has no row for"),
        "{e}"
    );
    let e = error_of(&damaged("duphst", "hst", |t| repeat_line(&t, 40)));
    assert!(
        e.contains("rm3.hst:41") && e.contains("duplicated row"),
        "{e}"
    );
}

#[test]
fn zero_period_on_a_finite_row_is_refused() {
    // A finite-frequency row of the .1 whose period was damaged to 0 (infinite frequency).
    let p = damaged("zeroper", "1", |t| {
        let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
        let l = &lines[999];
        let first = l.split_whitespace().next().unwrap().to_string();
        lines[999] = l.replacen(&first, "0.000000E+00", 1);
        lines.join("\n") + "\n"
    });
    let e = error_of(&p);
    assert!(e.contains("rm3.1:1000"), "{e}");
}

#[test]
fn wrong_body_count_is_refused() {
    // The .out announces a third body that the .1 does not have.
    let p = damaged("bodies", "out", |t| {
        let marker = " Body number: N= 2";
        let at = t.find(marker).expect("body 2 block");
        let block: String = t[at..].lines().take(16).collect::<Vec<_>>().join("\n");
        let third = block.replace("N= 2", "N= 3");
        let mut out = t.clone();
        out.insert_str(at, &(third + "\n\n"));
        out
    });
    // 3 bodies = 18 modes, but no file has coefficients for modes 13-18.
    let e = error_of(&p);
    assert!(
        e.contains("no added mass or damping for body 3 (modes 13–18)")
            && e.contains("wrong body count?"),
        "{e}"
    );
}

#[test]
fn depth_shallower_than_the_body_is_refused() {
    let p = damaged("depth", "out", |t| {
        t.replace(
            " Water depth:        infinite",
            " Water depth:        5.000000",
        )
    });
    let e = error_of(&p);
    assert!(e.contains("shallower than the body"), "{e}");
}
