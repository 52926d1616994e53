//! Argument validation and safe file output shared by the subcommands.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

/// A finite number strictly greater than zero, or an error naming the flag, value and range.
pub fn positive(flag: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{flag} = {v} is out of range: expected a finite number > 0")
    }
}

/// A finite number ≥ 0.
pub fn non_negative(flag: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        bail!("{flag} = {v} is out of range: expected a finite number >= 0")
    }
}

/// Any finite number.
pub fn finite(flag: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bail!("{flag} = {v} is out of range: expected a finite number")
    }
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
            positive(flag, v)
        })
        .collect()
}

/// Write `bytes` to `path` atomically: a temporary file in the same directory, then a rename,
/// so that an interrupted or failed run never leaves a half-written output.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .with_context(|| format!("--out {}: not a file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| {
        let _ = std::fs::remove_file(&tmp);
        format!("writing {}", path.display())
    })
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

    /// Move every staged file into the target directory.
    pub fn commit(mut self) -> Result<()> {
        for entry in std::fs::read_dir(&self.dir)? {
            let entry = entry?;
            std::fs::rename(entry.path(), self.target.join(entry.file_name()))?;
        }
        std::fs::remove_dir(&self.dir)?;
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
