//! Argument lists and safe file output shared by the subcommands (the range checks are the
//! workspace's one set, [`wec_waves::range`]).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
pub use wec_waves::range::{finite, non_negative, positive};

/// Write a progress or status line to stderr, ignoring a failure to do so (a full or closed
/// stderr must not abort a run: `eprint!` would panic).
pub fn progress(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut e = std::io::stderr().lock();
    let _ = e.write_fmt(args);
    let _ = e.flush();
}

/// Parse a comma-separated list of positive finite numbers (`"0.1,0.2, 0.5"`).
pub fn positive_list(flag: &str, s: &str) -> Result<Vec<f64>> {
    let items: Vec<&str> = s
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .collect();
    if items.is_empty() {
        bail!("{flag} is empty: expected a comma-separated list of numbers > 0");
    }
    items
        .iter()
        .map(|t| {
            let v: f64 = t.parse().map_err(|_| {
                anyhow::anyhow!("{flag}: '{t}' is not a number (expected a comma-separated list of numbers > 0)")
            })?;
            Ok(positive(flag, v)?)
        })
        .collect()
}

/// Write `bytes` to `path` by the output-file policy of [`wec_waves::files`]: a regular file
/// is replaced atomically (temporary file in the same directory, then rename, keeping mode and
/// owner), so a failed run never leaves a half-written output; a device or FIFO is written in
/// place, never replaced; a symbolic link is followed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    wec_waves::files::write_file(path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// A staging directory inside `dir` that is removed on drop unless committed; used to write a
/// set of files all-or-nothing.
pub struct Staging {
    dir: PathBuf,
    target: PathBuf,
    done: bool,
}

impl Staging {
    /// Create `target` if needed and a fresh staging directory inside it.
    pub fn new(target: &Path) -> Result<Self> {
        std::fs::create_dir_all(target)
            .with_context(|| format!("--out {}: cannot create the directory", target.display()))?;
        let dir = target.join(format!(".wec-staging-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir(&dir).with_context(|| format!("creating {}", dir.display()))?;
        Ok(Staging {
            dir,
            target: target.to_path_buf(),
            done: false,
        })
    }

    /// The staging directory to write into.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Write every staged file into the target directory by the output-file policy of
    /// [`wec_waves::files`] (an existing symlink, device or hard link there is respected).
    pub fn commit(mut self) -> Result<()> {
        let mut entries: Vec<_> = std::fs::read_dir(&self.dir)?.collect::<Result<_, _>>()?;
        entries.sort_by_key(|e| e.file_name());
        for entry in entries {
            let target = self.target.join(entry.file_name());
            let bytes = std::fs::read(entry.path())?;
            write_atomic(&target, &bytes)?;
        }
        std::fs::remove_dir_all(&self.dir)?;
        self.done = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// Rename the library's field names in an error message to the command's flags: each
/// `FIELD = ` at the start of the message or after a space becomes `FLAG = ` (the library
/// validates once and names its fields; the command line knows the flags).
pub fn flag_names(e: impl std::fmt::Display, table: &[(&str, &str)]) -> anyhow::Error {
    let msg = e.to_string();
    let mut out = String::with_capacity(msg.len() + 16);
    let mut rest = msg.as_str();
    'scan: while !rest.is_empty() {
        let at_boundary = out.is_empty() || out.ends_with(' ');
        if at_boundary {
            for (field, flag) in table {
                if let Some(tail) = rest.strip_prefix(&format!("{field} = ")) {
                    out.push_str(flag);
                    out.push_str(" = ");
                    rest = tail;
                    continue 'scan;
                }
            }
        }
        let c = rest.chars().next().expect("not empty");
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    anyhow::anyhow!(out)
}

#[cfg(test)]
mod tests {
    #[test]
    fn flag_names_renames_fields_at_word_starts_only() {
        let t = [("te", "--te"), ("dt", "--dt")];
        assert_eq!(
            super::flag_names("invalid te = -1: must be", &t).to_string(),
            "invalid --te = -1: must be"
        );
        assert_eq!(
            super::flag_names("dt = 0 is out; gas_temperature = 3, rate = 1", &t).to_string(),
            "--dt = 0 is out; gas_temperature = 3, rate = 1"
        );
    }
}
