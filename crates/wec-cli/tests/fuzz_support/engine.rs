//! A small mutation fuzzer for the file readers (issue 11, "fuzzing as a habit").
//!
//! Stable Rust, no dependency: `cargo-fuzz` needs nightly and a C++ toolchain for libFuzzer,
//! and the readers here are line-oriented text parsers that a structure-aware mutator
//! (numbers replaced by hostile numbers, lines dropped, repeated, swapped, cut) reaches
//! faster than a coverage-guided bit flipper starting from the same seeds.
//!
//! Every input is run under `catch_unwind`; a panic, an input slower than
//! [`Config::slow_seconds`], or (in the binaries that install [`CappedAlloc`]) a single
//! allocation above the cap is a failure, written to the failure directory for
//! reproduction. Readers must return `Ok` or an error; both are fine.
//!
//! Used by `tests/fuzz.rs` (a short run in CI) and `examples/fuzz.rs` (the long run).

// Each user of this module calls a different subset.
#![allow(dead_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The largest single allocation a reader may make on a fuzz input (inputs are ≤ ~100 kB):
/// 256 MiB. Above it [`CappedAlloc`] prints the current target and aborts the process.
pub const ALLOC_CAP: usize = 256 << 20;

/// A global allocator that refuses (and reports) any single allocation above
/// [`ALLOC_CAP`]: an allocation sized by a count read from a file, unbounded by the file.
pub struct CappedAlloc;

/// Largest single allocation seen [bytes].
pub static LARGEST_ALLOC: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for CappedAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > ALLOC_CAP {
            // No allocation from here: write a fixed message, then abort.
            let msg = b"fuzz: single allocation above the cap; input in the failure directory (current.*)\n";
            let _ = std::io::Write::write_all(&mut std::io::stderr(), msg);
            std::process::abort();
        }
        LARGEST_ALLOC.fetch_max(layout.size(), Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > ALLOC_CAP {
            let msg = b"fuzz: single reallocation above the cap; input in the failure directory (current.*)\n";
            let _ = std::io::Write::write_all(&mut std::io::stderr(), msg);
            std::process::abort();
        }
        LARGEST_ALLOC.fetch_max(new_size, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// xoshiro-like 64-bit generator (SplitMix64): deterministic runs from a seed.
pub struct Rng(u64);

impl Rng {
    /// Seeded generator.
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// Next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (`n ≥ 1`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Hostile tokens a careless or hostile user writes.
const TOKENS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967295",
    "1000000000000000000",
    "1e18",
    "0x10",
    "1,5",
    "--",
    "-",
    "+",
    "E",
    "1E",
    "1.0E+",
    ".",
    "",
    " ",
    "\t",
    "\u{feff}",
    "\0",
    "\u{fffd}",
    "é",
    "\"",
    "\\",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "null",
    "true",
    "[]",
    "{}",
    "#",
    "\r\n",
    "\n",
];

/// One mutation of `input` (bytes), structure-aware for text.
pub fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    let n_mut = 1 + rng.below(4);
    for _ in 0..n_mut {
        let len = v.len();
        match rng.below(12) {
            // Flip a bit.
            0 if len > 0 => {
                let i = rng.below(len);
                v[i] ^= 1 << rng.below(8);
            }
            // Replace a byte.
            1 if len > 0 => {
                let i = rng.below(len);
                v[i] = rng.next() as u8;
            }
            // Truncate.
            2 if len > 0 => {
                let k = rng.below(len);
                v.truncate(k);
            }
            // Delete a range.
            3 if len > 1 => {
                let a = rng.below(len);
                let b = (a + 1 + rng.below(64)).min(len);
                v.drain(a..b);
            }
            // Duplicate a range.
            4 if len > 1 => {
                let a = rng.below(len);
                let b = (a + 1 + rng.below(256)).min(len);
                let chunk = v[a..b].to_vec();
                let at = rng.below(len);
                v.splice(at..at, chunk);
            }
            // Insert a hostile token.
            5 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let at = rng.below(len + 1);
                v.splice(at..at, t.iter().copied());
            }
            // Replace a whitespace-delimited word by a hostile token.
            6..=8 => {
                let words = word_spans(&v);
                if !words.is_empty() {
                    let (a, b) = words[rng.below(words.len())];
                    let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                    v.splice(a..b, t.iter().copied());
                }
            }
            // Line operations: drop, repeat, swap.
            _ => {
                let lines = line_spans(&v);
                if lines.len() > 1 {
                    let i = rng.below(lines.len());
                    let (a, b) = lines[i];
                    match rng.below(3) {
                        0 => {
                            v.drain(a..b);
                        }
                        1 => {
                            let l = v[a..b].to_vec();
                            v.splice(b..b, l);
                        }
                        _ => {
                            let j = rng.below(lines.len());
                            let (c, d) = lines[j];
                            if j > i && c >= b {
                                let l1 = v[a..b].to_vec();
                                let l2 = v[c..d].to_vec();
                                v.splice(c..d, l1);
                                v.splice(a..b, l2);
                            }
                        }
                    }
                }
            }
        }
    }
    v
}

fn word_spans(v: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &c) in v.iter().enumerate() {
        let ws = c.is_ascii_whitespace() || c == b',' || c == b'[' || c == b']';
        match (start, ws) {
            (None, false) => start = Some(i),
            (Some(s), true) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, v.len()));
    }
    out
}

fn line_spans(v: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut a = 0;
    for (i, &c) in v.iter().enumerate() {
        if c == b'\n' {
            out.push((a, i + 1));
            a = i + 1;
        }
    }
    if a < v.len() {
        out.push((a, v.len()));
    }
    out
}

/// Runs one input: `true` when the reader accepted it.
pub type RunFn = Box<dyn FnMut(&[u8]) -> bool>;

/// A fuzz target: seeds and a function that runs one input (returning whether the reader
/// accepted it; errors are fine).
pub struct Target {
    /// Name (used in reports and failure files).
    pub name: &'static str,
    /// Seed inputs (real files or generated ones).
    pub seeds: Vec<Vec<u8>>,
    /// Run one input; `Ok(true)` accepted, `Ok(false)` refused with an error.
    pub run: RunFn,
}

/// Run settings.
pub struct Config {
    /// Inputs to run per target.
    pub iterations: u64,
    /// RNG seed.
    pub seed: u64,
    /// An input taking longer than this is a failure (a hang) [s].
    pub slow_seconds: f64,
    /// Where failing inputs are written.
    pub failure_dir: PathBuf,
}

/// What a run found.
#[derive(Debug, Default, Clone)]
pub struct Outcome {
    /// Inputs run.
    pub inputs: u64,
    /// Inputs the reader accepted (the rest were refused with an error).
    pub accepted: u64,
    /// Panics (the input is saved).
    pub panics: u64,
    /// Inputs slower than the limit.
    pub slow: u64,
    /// Slowest input [s].
    pub slowest: f64,
    /// Failure files written.
    pub failures: Vec<PathBuf>,
}

/// Fuzz `target` by `cfg`: seeds first, then mutations of seeds and of accepted inputs.
pub fn fuzz(target: &mut Target, cfg: &Config) -> Outcome {
    let mut rng = Rng::new(cfg.seed ^ hash(target.name));
    let mut out = Outcome::default();
    let mut pool: Vec<Vec<u8>> = target.seeds.clone();
    let _ = fs::create_dir_all(&cfg.failure_dir);
    let current = cfg.failure_dir.join(format!("current.{}", target.name));
    // Panics are caught and counted; keep the default hook from printing each one.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for k in 0..cfg.iterations {
        let input = if (k as usize) < target.seeds.len() {
            target.seeds[k as usize].clone()
        } else {
            let base = &pool[rng.below(pool.len())];
            mutate(&mut rng, base)
        };
        // Kept on disk while it runs: an abort (allocation cap) leaves it for reproduction.
        if k % 64 == 0 || cfg.iterations <= 100_000 {
            let _ = fs::write(&current, &input);
        }
        let t0 = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(|| (target.run)(&input)));
        let dt = t0.elapsed().as_secs_f64();
        out.inputs += 1;
        out.slowest = out.slowest.max(dt);
        match r {
            Ok(true) => {
                out.accepted += 1;
                if pool.len() < 256 && input.len() < 200_000 {
                    pool.push(input.clone());
                }
            }
            Ok(false) => {}
            Err(_) => {
                out.panics += 1;
                let p = cfg.failure_dir.join(format!("panic-{}-{k}", target.name));
                let _ = fs::write(&p, &input);
                out.failures.push(p);
            }
        }
        if dt > cfg.slow_seconds {
            out.slow += 1;
            let p = cfg.failure_dir.join(format!("slow-{}-{k}", target.name));
            let _ = fs::write(&p, &input);
            out.failures.push(p);
        }
    }
    std::panic::set_hook(hook);
    let _ = fs::remove_file(&current);
    out
}

fn hash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x1000_0000_01b3)
    })
}

/// The repository root (from this crate's manifest directory).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every reader target, seeded with the repository's real files (RM3 WAMIT trimmed to four
/// frequency groups so that one input is small, the Ex. 3.3 HydroData JSON, a sampled
/// hemisphere JSON) and generated meshes (GDF, NEMOH, ASCII and binary STL), spectrum CSV.
/// `work` is a private scratch directory for the path-based readers.
pub fn all_targets(work: &Path) -> Vec<Target> {
    let _ = fs::create_dir_all(work);
    vec![
        wamit_target(work),
        hydro_json_target(work),
        gdf_target(),
        nemoh_target(),
        stl_target(),
        spectrum_target(),
        case_toml_target(),
    ]
}

/// RM3 WAMIT files trimmed to the zero/infinite-frequency groups and two mid-band
/// frequencies; an input is one of `.1`, `.3`, `.hst`, `.out` (chosen by its first byte,
/// which is dropped) mutated, the others intact.
fn wamit_target(work: &Path) -> Target {
    let dir = repo_root().join("data/rm3");
    let read = |e: &str| fs::read_to_string(dir.join(format!("rm3.{e}"))).expect("RM3 data");
    let one = read("1");
    // The zero- and infinite-frequency groups (the first two) and two mid-band frequencies
    // (the lowest finite ones hold BEM-noise negative damping that the strict reader
    // refuses when they are all a DOF has).
    let keep: Vec<String> = {
        let mut pers: Vec<String> = Vec::new();
        for l in one.lines().skip(1) {
            let p = l.split_whitespace().next().unwrap_or("").to_string();
            if !pers.contains(&p) {
                pers.push(p);
            }
        }
        let mid = pers.len() / 2;
        vec![
            pers[0].clone(),
            pers[1].clone(),
            pers[mid].clone(),
            pers[mid + 1].clone(),
        ]
    };
    let trim = |t: &str| -> String {
        let mut out = String::new();
        for (i, l) in t.lines().enumerate() {
            let p = l.split_whitespace().next().unwrap_or("");
            if i == 0 || keep.iter().any(|k| k == p) {
                out.push_str(l);
                out.push('\n');
            }
        }
        out
    };
    let files: Vec<(&'static str, String)> = vec![
        ("1", trim(&one)),
        ("3", trim(&read("3"))),
        ("hst", read("hst")),
        ("out", read("out")),
    ];
    let wdir = work.join("wamit");
    let _ = fs::create_dir_all(&wdir);
    for (e, t) in &files {
        fs::write(wdir.join(format!("rm3.{e}")), t).unwrap();
    }
    fs::write(wdir.join("rm3.cfg"), read("cfg")).unwrap();
    fs::write(wdir.join("rm3.mmx"), read("mmx")).unwrap();
    let seeds = files
        .iter()
        .enumerate()
        .map(|(k, (_, t))| {
            let mut v = vec![k as u8];
            v.extend_from_slice(t.as_bytes());
            v
        })
        .collect();
    let originals = files.clone();
    let prefix = wdir.join("rm3");
    let mut dirty: Option<usize> = None;
    Target {
        name: "wamit",
        seeds,
        run: Box::new(move |input: &[u8]| {
            if input.is_empty() {
                return false;
            }
            let k = input[0] as usize % originals.len();
            if let Some(d) = dirty.take() {
                if d != k {
                    let (e, t) = &originals[d];
                    fs::write(wdir.join(format!("rm3.{e}")), t).unwrap();
                }
            }
            fs::write(wdir.join(format!("rm3.{}", originals[k].0)), &input[1..]).unwrap();
            dirty = Some(k);
            wec_hydro::wamit::read_wamit(&prefix).is_ok()
        }),
    }
}

fn hydro_json_target(work: &Path) -> Target {
    let ex33 = fs::read(repo_root().join("examples/data/ex33-a5.json")).expect("Ex. 3.3 data");
    let h = wec_hydro::Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let omega: Vec<f64> = (1..=8).map(|k| 0.3 * k as f64).collect();
    let sampled = wec_hydro::sample_hydrodynamics(&h, &omega, &[0.0]).unwrap();
    let p = work.join("seed.json");
    wec_hydro::write_hydro_json(&sampled, &p).unwrap();
    let hemi = fs::read(&p).unwrap();
    let path = work.join("input.json");
    Target {
        name: "hydro-json",
        seeds: vec![ex33, hemi],
        run: Box::new(move |input: &[u8]| {
            fs::write(&path, input).unwrap();
            wec_hydro::read_hydro_json(&path).is_ok()
        }),
    }
}

/// Small generated meshes: a hemisphere (full) and a quarter box.
fn seed_meshes() -> Vec<wec_bem::Mesh> {
    use wec_bem::mesh::generate::{hemisphere, rectangular_box};
    use wec_bem::symmetry::Symmetry;
    let h = hemisphere(5.0, 12, 4)
        .unwrap()
        .mesh(Symmetry::None)
        .unwrap()
        .part;
    let b = rectangular_box(4.0, 2.0, 1.0, 4, 2, 2).unwrap();
    vec![h, b]
}

fn gdf_text(m: &wec_bem::Mesh) -> String {
    let mut s = format!("fuzz seed\n1.0 9.81\n0 0\n{}\n", m.n_panels());
    for f in &m.faces {
        let idx = f.indices();
        for k in 0..4 {
            let p = m.vertices[idx[k.min(idx.len() - 1)]];
            s.push_str(&format!("{} {} {}\n", p.x, p.y, p.z));
        }
    }
    s
}

fn nemoh_text(m: &wec_bem::Mesh) -> String {
    let mut s = String::from("2 0\n");
    for (i, p) in m.vertices.iter().enumerate() {
        s.push_str(&format!("{} {} {} {}\n", i + 1, p.x, p.y, p.z));
    }
    s.push_str("0 0 0 0\n");
    for f in &m.faces {
        let idx = f.indices();
        let q: Vec<usize> = (0..4).map(|k| idx[k.min(idx.len() - 1)] + 1).collect();
        s.push_str(&format!("{} {} {} {}\n", q[0], q[1], q[2], q[3]));
    }
    s.push_str("0 0 0 0\n");
    s
}

fn stl_ascii(m: &wec_bem::Mesh) -> String {
    let mut s = String::from("solid fuzz\n");
    for f in &m.faces {
        let idx = f.indices();
        for tri in [[0, 1, 2], [0, 2, 3]] {
            if tri[2] >= idx.len() {
                continue;
            }
            s.push_str("facet normal 0 0 0\n outer loop\n");
            for &t in &tri {
                let p = m.vertices[idx[t]];
                s.push_str(&format!("  vertex {} {} {}\n", p.x, p.y, p.z));
            }
            s.push_str(" endloop\nendfacet\n");
        }
    }
    s.push_str("endsolid fuzz\n");
    s
}

fn stl_binary(m: &wec_bem::Mesh) -> Vec<u8> {
    let mut tris = Vec::new();
    for f in &m.faces {
        let idx = f.indices();
        tris.push([idx[0], idx[1], idx[2]]);
        if idx.len() == 4 {
            tris.push([idx[0], idx[2], idx[3]]);
        }
    }
    let mut v = vec![0u8; 80];
    v.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        v.extend_from_slice(&[0u8; 12]);
        for k in t {
            let p = m.vertices[k];
            for c in [p.x, p.y, p.z] {
                v.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        v.extend_from_slice(&[0, 0]);
    }
    v
}

fn gdf_target() -> Target {
    Target {
        name: "gdf",
        seeds: seed_meshes()
            .iter()
            .map(|m| gdf_text(m).into_bytes())
            .collect(),
        run: Box::new(|input: &[u8]| {
            let s = String::from_utf8_lossy(input);
            wec_bem::mesh::io::read_gdf_str(&s, "fuzz.gdf").is_ok()
        }),
    }
}

fn nemoh_target() -> Target {
    Target {
        name: "nemoh",
        seeds: seed_meshes()
            .iter()
            .map(|m| nemoh_text(m).into_bytes())
            .collect(),
        run: Box::new(|input: &[u8]| {
            let s = String::from_utf8_lossy(input);
            wec_bem::mesh::io::read_nemoh_str(&s, "fuzz.dat").is_ok()
        }),
    }
}

fn stl_target() -> Target {
    let ms = seed_meshes();
    let mut seeds: Vec<Vec<u8>> = ms.iter().map(|m| stl_ascii(m).into_bytes()).collect();
    seeds.extend(ms.iter().map(stl_binary));
    Target {
        name: "stl",
        seeds,
        run: Box::new(|input: &[u8]| wec_bem::mesh::io::read_stl_bytes(input, "fuzz.stl").is_ok()),
    }
}

fn spectrum_target() -> Target {
    let mut csv = String::from("omega,S\n");
    for k in 1..=20 {
        let w = 0.2 * k as f64;
        csv.push_str(&format!("{w},{}\n", (-(w - 1.0) * (w - 1.0)).exp()));
    }
    Target {
        name: "spectrum-csv",
        seeds: vec![csv.into_bytes()],
        run: Box::new(|input: &[u8]| wec_waves::Tabulated::from_csv_reader(input).is_ok()),
    }
}

/// Case files (`wec_case::file::parse`: the TOML schema, the resolver and the case checks):
/// the shipped hemisphere and Ex. 3.3 examples and generated cases that use every table
/// (`[control]`, `[[drag]]`, `[[mooring]]`, an irregular sea, the time domain). Parsed as if
/// in `examples/`, so that relative data paths resolve; not run.
pub fn case_toml_target() -> Target {
    let dir = repo_root().join("examples");
    let mut seeds: Vec<Vec<u8>> = [
        "hemisphere-optimal.toml",
        "hemisphere-latching.toml",
        "hemisphere-hydraulic.toml",
        "ex33.toml",
    ]
    .iter()
    .map(|n| fs::read(dir.join(n)).expect("example case"))
    .collect();
    let head = "[hydro.h]\nhemisphere = { radius = 5.0 }\ndensity = 1025.0\n\n[[body]]\nname = \"b\"\nhydro = \"h\"\n";
    seeds.push(
        format!(
            "{head}\n[[pto]]\nname = \"p\"\nbody = \"b\"\n\n[control]\nkind = \"optimal\"\nmax_force = 2e5\nmax_stroke = 1.5\nmax_velocity = 3.0\nharmonics = 8\ncollocation = 40\nobjective = \"electrical\"\nforce_limit_on = \"body\"\ndrive_train = {{ gear_ratio = 10.0, torque_constant = 5.0, winding_resistance = 0.1, inertia = 2.0, friction = 1.0 }}\n\n[[drag]]\nbody = \"b\"\ndrag_coefficient = 1.0\narea = 78.5\nwave_velocity = false\n\n[waves]\nkind = \"irregular\"\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 10.0\nomega_min = 0.3\nomega_max = 1.5\ncomponents = 24\nseed = 3\n"
        )
        .into_bytes(),
    );
    seeds.push(
        format!(
            "title = \"t\"\n{head}\n[[pto]]\nname = \"p\"\nbody = \"b\"\ndamping = 1e5\nstiffness = -1e4\nmax_force = 1e5\ndeclutch_within = 0.2\nstroke_limit = [-2.0, 2.0]\nend_stop_stiffness = 1e7\n\n[[mooring]]\nbody = \"b\"\nstiffness = 1e4\ndamping = 1e3\n\n[waves]\nkind = \"regular\"\nheight = 2.0\nperiod = 8.0\nheading = 30.0\n\n[analysis]\ndomain = \"time\"\ndt = 0.05\nduration = 100.0\nramp = 10.0\nradiation = \"state-space\"\nmemory = 20.0\naverage_from = 50.0\nrecord_every = 2\n"
        )
        .into_bytes(),
    );
    let path = dir.join("fuzz-input.toml");
    Target {
        name: "case-toml",
        seeds,
        run: Box::new(move |input: &[u8]| match std::str::from_utf8(input) {
            Ok(text) => wec_case::file::parse(&path, text).is_ok(),
            Err(_) => false,
        }),
    }
}

/// The command-line layer: the built `wec` binary run on mutated argument lists (one
/// argument per line) of `freq`, `time`, `run` and `hydro`, in a scratch directory, with a
/// 512 MiB memory limit. A panic (exit 101), an abort or a signal, or a run past the time
/// limit is a failure (the child is killed at `kill_after` seconds). Inputs whose first
/// argument is another subcommand, or that name an output (`--out`, `--csv`, a `/`), are
/// not run: the fuzzer must not write outside its directory.
pub fn cli_target(bin: PathBuf, work: &Path, kill_after: f64) -> Target {
    let _ = fs::create_dir_all(work);
    let case = "[hydro.h]\nhemisphere = { radius = 5.0 }\n\n[[body]]\nname = \"body\"\nhydro = \"h\"\n\n[[pto]]\nname = \"pto\"\nbody = \"body\"\n\n[control]\nkind = \"optimal\"\nmax_stroke = 1.0\n\n[waves]\nkind = \"regular\"\nperiod = 9.0\namplitude = 1.0\n";
    fs::write(work.join("case.toml"), case).expect("scratch case");
    let seeds: Vec<Vec<u8>> = [
        "freq --radius 5 --period 9 --amplitude 1 --damping 1e5 --json",
        "freq --radius 5 --period 9 --amplitude 1 --optimize damping,stiffness --json",
        "freq --radius 5 --period 9 --amplitude 1 --control optimal --max-stroke 1 --max-force 3e5 --json",
        "freq --radius 5 --spectrum pm --hs 1.5 --te 9 --optimize damping --json",
        "freq --radius 5 --spectrum jonswap --hs 2 --tp 10 --gamma 2 --omega-min 0.3 --omega-max 1.5 --components 24 --control optimal --max-velocity 2 --json",
        "time --radius 5 --period 9 --amplitude 1 --damping 1e5 --duration 60 --ramp 10 --json",
        "time --radius 5 --period 9 --amplitude 1 --pto coulomb --force 1e5 --latching-r 2 --duration 60 --json",
        "time --radius 5 --spectrum pm --hs 1.5 --te 9 --damping 1e5 --duration 120 --dt 0.2 --radiation state-space --json",
        "run case.toml --json",
        "run case.toml --domain frequency --coupling off",
        "hydro hemisphere --radius 5 --omega 0.5,1,2 --json",
        "--memory-limit 1G freq --radius 5 --period 9 --amplitude 1 --damping-star 1",
    ]
    .iter()
    .map(|s| s.replace(' ', "\n").into_bytes())
    .collect();
    let work = work.to_path_buf();
    Target {
        name: "cli-args",
        seeds,
        run: Box::new(move |input: &[u8]| {
            use std::os::unix::ffi::OsStrExt;
            let args: Vec<&[u8]> = input.split(|&b| b == b'\n').collect();
            let first = args
                .iter()
                .find(|a| !a.starts_with(b"-") && !a.iter().all(u8::is_ascii_digit) && *a != b"1G");
            let allowed =
                matches!(first, Some(&a) if [&b"freq"[..], b"time", b"run", b"hydro"].contains(&a));
            let writes = args.iter().any(|a| {
                a.contains(&b'/')
                    || a.windows(3).any(|w| w == b"out" || w == b"csv")
                    || a.windows(6).any(|w| w == b"export")
            });
            // An argument cannot hold a NUL byte (the OS cannot pass it).
            if !allowed || writes || input.contains(&0) {
                return false;
            }
            let mut child = std::process::Command::new(&bin)
                .args(args.iter().map(|a| std::ffi::OsStr::from_bytes(a)))
                .current_dir(&work)
                .env("WEC_MEMORY_LIMIT", "512M")
                .stdin(std::process::Stdio::null())
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
                .expect("spawn wec");
            let t0 = Instant::now();
            let status = loop {
                if let Some(s) = child.try_wait().expect("wait") {
                    break Some(s);
                }
                if t0.elapsed().as_secs_f64() > kill_after {
                    let _ = child.kill();
                    let _ = child.wait();
                    break None;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            };
            match status.map(|s| s.code()) {
                // Killed at the time limit: the engine records it as slow.
                None => false,
                Some(Some(0)) => true,
                Some(Some(2)) => false,
                Some(code) => {
                    panic!("wec exited with {code:?} (101: panic, 134/None: abort or signal)")
                }
            }
        }),
    }
}
