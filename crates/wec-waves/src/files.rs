//! Reading input files with bounds and writing output files safely: one policy for every file
//! `wec` reads (WAMIT, HydroData JSON, case files, meshes, spectra) and writes (HydroData JSON,
//! time-series CSV, meshes, figures). It lives in the lowest crate so that every reader and
//! writer of the workspace shares it.
//!
//! ## Reading
//!
//! [`read_text`] and [`read_bytes`] read at most [`max_input_bytes`] (default
//! [`DEFAULT_MAX_INPUT_BYTES`], overridable by the environment variable `WEC_MAX_INPUT_BYTES`,
//! e.g. `2G`), in chunks, so `/dev/zero`, a FIFO or a huge file fails fast with a message
//! instead of exhausting memory. [`read_text`] also refuses NUL bytes (binary data) as soon as
//! it sees one, requires UTF-8 and drops a leading UTF-8 byte-order mark, so every text format
//! treats a BOM alike.
//!
//! ## Writing
//!//!
//! [`write_file`] decides by what is at the path (after following symbolic links):
//!
//! | at the path | what happens |
//! |---|---|
//! | nothing | the bytes go to a temporary file in the same directory, are flushed to disk and renamed to the path: a failed or interrupted run never leaves a partial file |
//! | a regular file with one link | the same, and the new file gets the old file's permission bits and (where the process may) its owner and group |
//! | a regular file with several hard links | the bytes are first written to a temporary file (so generating them and the disk space are checked), then written **in place** into the existing file, so every link sees the new content; only a failure during that final copy can leave the file incomplete, and the error then says so |
//! | a symbolic link | followed (up to 40 levels, also when dangling): the policy applies to its target, the link itself stays |
//! | a character device (`/dev/null`, a terminal) or a FIFO | written in place; the node is never replaced |
//! | a directory, block device or socket | refused with an error naming the path and what it is |
//!
//! Errors name the path the user gave, never the temporary file. Written by hand (no crate):
//! the policy above is the point, and it is a few dozen lines on `std` alone.

use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Write `bytes` to `path` by the policy of the module doc. The error does not name the path
/// (callers wrap it with their own file error); it never names the temporary file.
pub fn write_file(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if path.as_os_str().is_empty() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the path is empty",
        ));
    }
    let target = resolve_symlinks(path)?;
    match fs::metadata(&target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => replace(&target, bytes, None),
        Err(e) => Err(e),
        Ok(m) if m.is_file() => {
            if link_count(&m) > 1 {
                write_hard_linked(&target, bytes)
            } else {
                replace(&target, bytes, Some(&m))
            }
        }
        Ok(m) if m.is_dir() => Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is a directory, expected a file name",
        )),
        Ok(m) => match special_kind(&m) {
            Special::InPlace => write_in_place(&target, bytes),
            Special::Refuse(what) => Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("is a {what}; refusing to write a result file to it"),
            )),
        },
    }
}

/// Default cap on the size of an input file: 512 MiB (far above any BEM table or mesh the
/// project reads; a 20 000-panel GDF is about 4 MB).
pub const DEFAULT_MAX_INPUT_BYTES: u64 = 512 << 20;

/// The input-size cap in bytes: `WEC_MAX_INPUT_BYTES` (a byte count with an optional
/// `K`/`M`/`G` suffix, powers of 1024) or [`DEFAULT_MAX_INPUT_BYTES`].
pub fn max_input_bytes() -> u64 {
    std::env::var("WEC_MAX_INPUT_BYTES")
        .ok()
        .and_then(|v| crate::limits::parse_bytes(&v))
        .unwrap_or(DEFAULT_MAX_INPUT_BYTES)
}

/// Read at most [`max_input_bytes`] from `path`; a longer input is an error (the message
/// gives the cap and how to raise it). Reads in chunks: nothing is allocated beyond what the
/// input actually delivers.
pub fn read_bytes(path: &Path) -> io::Result<Vec<u8>> {
    read_capped(path, max_input_bytes(), false)
}

/// Read a UTF-8 text file by [`read_bytes`]' cap; refuses NUL bytes (binary data) at the
/// first chunk that has one and invalid UTF-8 (naming the byte offset), and drops a leading
/// byte-order mark.
pub fn read_text(path: &Path) -> io::Result<String> {
    let bytes = read_capped(path, max_input_bytes(), true)?;
    let mut s = String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    if s.starts_with('\u{feff}') {
        s.drain(..'\u{feff}'.len_utf8());
    }
    Ok(s)
}

fn read_capped(path: &Path, cap: u64, text: bool) -> io::Result<Vec<u8>> {
    let mut f = fs::File::open(path)?;
    let m = f.metadata()?;
    if m.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is a directory, expected a file",
        ));
    }
    let too_big = || {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "larger than the input limit of {cap} bytes (set WEC_MAX_INPUT_BYTES to raise it)"
            ),
        )
    };
    if m.is_file() && m.len() > cap {
        return Err(too_big());
    }
    let hint = if m.is_file() { m.len() } else { 0 };
    let mut out = Vec::with_capacity(hint.min(cap) as usize);
    let mut chunk = vec![0u8; 1 << 16];
    loop {
        let n = match f.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if text {
            if let Some(k) = chunk[..n].iter().position(|&b| b == 0) {
                return Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!("not a text file (NUL byte at offset {})", out.len() + k),
                ));
            }
        }
        if (out.len() + n) as u64 > cap {
            return Err(too_big());
        }
        out.extend_from_slice(&chunk[..n]);
    }
    Ok(out)
}

/// Follow symbolic links from `path` to the final target (which need not exist).
fn resolve_symlinks(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let t = fs::read_link(&p)?;
                p = if t.is_absolute() {
                    t
                } else {
                    p.parent().unwrap_or(Path::new("")).join(t)
                };
            }
            Ok(_) => return Ok(p),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

enum Special {
    InPlace,
    Refuse(&'static str),
}

#[cfg(unix)]
fn special_kind(m: &fs::Metadata) -> Special {
    use std::os::unix::fs::FileTypeExt;
    let ft = m.file_type();
    if ft.is_char_device() || ft.is_fifo() {
        Special::InPlace
    } else if ft.is_block_device() {
        Special::Refuse("block device")
    } else if ft.is_socket() {
        Special::Refuse("socket")
    } else {
        Special::Refuse("special file")
    }
}

#[cfg(not(unix))]
fn special_kind(_m: &fs::Metadata) -> Special {
    Special::Refuse("special file")
}

#[cfg(unix)]
fn link_count(m: &fs::Metadata) -> u64 {
    use std::os::unix::fs::MetadataExt;
    m.nlink()
}

#[cfg(not(unix))]
fn link_count(_m: &fs::Metadata) -> u64 {
    1
}

/// A fresh temporary file name next to `target`, and its directory.
fn temp_next_to(target: &Path) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path has no file name"))?;
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Ok(dir.join(format!(
        ".{}.wec-tmp-{}-{}",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    )))
}

/// Write `bytes` to a new temporary file next to `target` (flushed to disk), with the
/// permissions and owner of `like` where given. The file is removed on error.
fn stage(target: &Path, bytes: &[u8], like: Option<&fs::Metadata>) -> io::Result<PathBuf> {
    let tmp = temp_next_to(target)?;
    let result = (|| {
        let mut f = fs::File::create_new(&tmp)?;
        if let Some(m) = like {
            copy_owner_and_mode(&f, m)?;
        }
        f.write_all(bytes)?;
        f.sync_all()
    })();
    match result {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

#[cfg(unix)]
fn copy_owner_and_mode(f: &fs::File, m: &fs::Metadata) -> io::Result<()> {
    use std::os::unix::fs::{fchown, MetadataExt};
    // Owner first (chown may clear set-id bits), then the mode. Changing the owner needs
    // privileges; without them the new file keeps the writer's owner, as any editor does.
    let _ = fchown(f, Some(m.uid()), Some(m.gid()));
    f.set_permissions(m.permissions())
}

#[cfg(not(unix))]
fn copy_owner_and_mode(f: &fs::File, m: &fs::Metadata) -> io::Result<()> {
    f.set_permissions(m.permissions())
}

/// Write-then-rename over `target` (absent, or a regular file with one link).
fn replace(target: &Path, bytes: &[u8], like: Option<&fs::Metadata>) -> io::Result<()> {
    let tmp = stage(target, bytes, like)?;
    fs::rename(&tmp, target).inspect_err(|_| {
        let _ = fs::remove_file(&tmp);
    })
}

/// A regular file with several hard links: stage (checks generation and space), then copy in
/// place so that every link keeps pointing at the same, updated file.
fn write_hard_linked(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = stage(target, bytes, None)?;
    let result = (|| {
        let mut f = fs::OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(target)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    let _ = fs::remove_file(&tmp);
    result.map_err(|e| {
        io::Error::new(
            e.kind(),
            format!("{e} (while rewriting the hard-linked file in place; it may be incomplete)"),
        )
    })
}

/// A character device or FIFO: open for writing without creating or truncating, write.
fn write_in_place(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = fs::OpenOptions::new().write(true).open(target)?;
    f.write_all(bytes)?;
    f.flush()
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::{MetadataExt, PermissionsExt};

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("wec-output-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn new_and_replaced_regular_files() {
        let d = tmpdir("regular");
        let p = d.join("a.txt");
        write_file(&p, b"one").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"one");
        fs::set_permissions(&p, fs::Permissions::from_mode(0o640)).unwrap();
        write_file(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        assert_eq!(
            fs::metadata(&p).unwrap().permissions().mode() & 0o7777,
            0o640
        );
        // No temporary file is left behind.
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn symlink_is_followed_and_kept() {
        let d = tmpdir("symlink");
        let real = d.join("real.txt");
        fs::write(&real, b"old").unwrap();
        let link = d.join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        write_file(&link, b"new").unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(&real).unwrap(), b"new");
        // A dangling link creates its target.
        let dangling = d.join("dangling");
        std::os::unix::fs::symlink("made.txt", &dangling).unwrap();
        write_file(&dangling, b"x").unwrap();
        assert_eq!(fs::read(d.join("made.txt")).unwrap(), b"x");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn hard_links_stay_linked() {
        let d = tmpdir("hardlink");
        let a = d.join("a");
        let b = d.join("b");
        fs::write(&a, b"old content").unwrap();
        fs::hard_link(&a, &b).unwrap();
        write_file(&a, b"new").unwrap();
        assert_eq!(fs::read(&b).unwrap(), b"new");
        assert_eq!(
            fs::metadata(&a).unwrap().ino(),
            fs::metadata(&b).unwrap().ino()
        );
        assert_eq!(fs::read_dir(&d).unwrap().count(), 2);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn directory_refused_and_missing_parent_named() {
        let d = tmpdir("dir");
        let e = write_file(&d, b"x").unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
        let e = write_file(&d.join("no/such/file"), b"x")
            .unwrap_err()
            .to_string();
        assert!(!e.contains("wec-tmp"), "{e}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn dev_zero_is_refused_at_once() {
        let e = read_text(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(e.contains("NUL byte at offset 0"), "{e}");
        let e = read_capped(Path::new("/dev/zero"), 1 << 20, false)
            .unwrap_err()
            .to_string();
        assert!(e.contains("input limit of 1048576 bytes"), "{e}");
    }

    #[test]
    fn bom_is_dropped() {
        let d = tmpdir("bom");
        let p = d.join("b.json");
        fs::write(&p, "\u{feff}{}").unwrap();
        assert_eq!(read_text(&p).unwrap(), "{}");
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn dev_full_is_an_error() {
        let e = write_file(Path::new("/dev/full"), b"x").unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}"); // ENOSPC
        assert!(!fs::metadata("/dev/full").unwrap().file_type().is_file());
    }
}
