//! The memory budget: estimate before allocating, refuse with numbers above a limit.
//!
//! Every large allocation whose size follows from user input (wave components, time series,
//! BEM influence matrices) is first checked by [`check_memory`] against [`memory_limit`]:
//!
//! 1. a value set in-process by [`set_memory_limit`] (the CLI's `--memory-limit`), else
//! 2. the environment variable `WEC_MEMORY_LIMIT` (bytes, optional `K`/`M`/`G`/`T` suffix in
//!    powers of 1024, e.g. `8G`), else
//! 3. 90 % of `MemAvailable` in `/proc/meminfo` at the first call, else
//! 4. [`FALLBACK_MEMORY_LIMIT`] (4 GiB) where `/proc/meminfo` cannot be read.
//!
//! The estimates are of the dominant arrays only (a lower bound on the real peak), so a
//! refusal is never a false alarm; the limit leaves room for the rest.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use crate::error::WavesError;

/// Limit used where the available memory cannot be read: 4 GiB.
pub const FALLBACK_MEMORY_LIMIT: u64 = 4 << 30;

static OVERRIDE: AtomicU64 = AtomicU64::new(0);

/// Set the memory limit for this process [bytes] (0 restores the default).
pub fn set_memory_limit(bytes: u64) {
    OVERRIDE.store(bytes, Ordering::Relaxed);
}

/// The memory limit in bytes, by the rules of the module doc.
pub fn memory_limit() -> u64 {
    let o = OVERRIDE.load(Ordering::Relaxed);
    if o > 0 {
        return o;
    }
    if let Some(b) = std::env::var("WEC_MEMORY_LIMIT")
        .ok()
        .and_then(|v| parse_bytes(&v))
    {
        return b;
    }
    static DEFAULT: OnceLock<u64> = OnceLock::new();
    *DEFAULT.get_or_init(|| {
        available_memory()
            .map(|a| a / 10 * 9)
            .unwrap_or(FALLBACK_MEMORY_LIMIT)
    })
}

/// Where the limit came from, for messages.
fn limit_source() -> &'static str {
    if OVERRIDE.load(Ordering::Relaxed) > 0 {
        "--memory-limit"
    } else if std::env::var("WEC_MEMORY_LIMIT")
        .ok()
        .and_then(|v| parse_bytes(&v))
        .is_some()
    {
        "WEC_MEMORY_LIMIT"
    } else {
        "90% of available memory; set --memory-limit or WEC_MEMORY_LIMIT to change"
    }
}

/// `MemAvailable` from `/proc/meminfo` [bytes].
fn available_memory() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = s.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

/// Parse a byte count with an optional binary suffix (`512M`, `8G`, `1.5G`, `1000000`).
/// `None` for anything else, zero or negative.
pub fn parse_bytes(s: &str) -> Option<u64> {
    let s = s.trim();
    let (num, mult) = match s.char_indices().last()? {
        (i, c) if c.is_ascii_alphabetic() => {
            let m: u64 = match c.to_ascii_uppercase() {
                'K' => 1 << 10,
                'M' => 1 << 20,
                'G' => 1 << 30,
                'T' => 1 << 40,
                'B' => 1,
                _ => return None,
            };
            (&s[..i], m)
        }
        _ => (s, 1),
    };
    let v: f64 = num.trim().parse().ok()?;
    let b = v * mult as f64;
    (b.is_finite() && b >= 1.0 && b < u64::MAX as f64).then_some(b as u64)
}

/// Bytes for `count` items of `item_bytes` each, saturating (so that absurd counts give a
/// huge estimate instead of an overflow).
pub fn bytes_for(count: u64, item_bytes: u64) -> u64 {
    count.saturating_mul(item_bytes)
}

/// Human-readable size (`3.2 GB`, decimal units as `free -h --si` prints).
pub fn format_bytes(b: u64) -> String {
    let b = b as f64;
    if b >= 1e12 {
        format!("{:.3e} bytes", b)
    } else if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.1} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

/// Refuse `bytes` for `what` above [`memory_limit`]: the error names what, the estimate (and
/// `detail`, how it was computed) and the limit with its source.
pub fn check_memory(what: &str, bytes: u64, detail: &str) -> Result<(), WavesError> {
    let limit = memory_limit();
    if bytes <= limit {
        return Ok(());
    }
    Err(WavesError::Resource(format!(
        "{what} would need about {} ({detail}), above the memory limit of {} ({})",
        format_bytes(bytes),
        format_bytes(limit),
        limit_source()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_sizes() {
        assert_eq!(parse_bytes("1000"), Some(1000));
        assert_eq!(parse_bytes("8G"), Some(8 << 30));
        assert_eq!(parse_bytes("512m"), Some(512 << 20));
        assert_eq!(parse_bytes("1.5K"), Some(1536));
        assert_eq!(parse_bytes("0"), None);
        assert_eq!(parse_bytes("-1G"), None);
        assert_eq!(parse_bytes("lots"), None);
        assert_eq!(parse_bytes(""), None);
    }

    #[test]
    fn refuses_with_numbers() {
        let e = check_memory("the test", u64::MAX, "2^64 - 1 bytes")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("the test would need about") && e.contains("memory limit"),
            "{e}"
        );
        assert!(check_memory("a little", 1000, "1 kB").is_ok());
        assert_eq!(bytes_for(u64::MAX, 8), u64::MAX);
    }
}
