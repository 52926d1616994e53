//! Shared pieces of the text readers: bounded file reading, Fortran reals, Tecplot zones.
//!
//! Written here rather than taken from a crate: the formats are a few dozen lines each of
//! whitespace-separated Fortran numbers, and no maintained pure-Rust crate reads NEMOH's
//! Tecplot output or AQWA's `.AH1` (the crates on crates.io for Tecplot bind the C library).

use std::io::Read;
use std::path::Path;

use crate::error::HydroError;

/// Largest text file a reader accepts [bytes]; the biggest real BEM outputs are tens of MB.
pub const MAX_TEXT_BYTES: u64 = 512 * 1024 * 1024;

/// Read a regular file as text, refusing devices, FIFOs and files above [`MAX_TEXT_BYTES`].
pub(crate) fn read_text_bounded(path: &Path) -> Result<String, HydroError> {
    let io = |source| HydroError::Io {
        file: path.display().to_string(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(parse_error(path, 0, "not a regular file"));
    }
    if meta.len() > MAX_TEXT_BYTES {
        return Err(parse_error(
            path,
            0,
            format!(
                "{} bytes is larger than the {} bytes a BEM text file may have",
                meta.len(),
                MAX_TEXT_BYTES
            ),
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_TEXT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    String::from_utf8(bytes).or_else(|e| {
        // Latin-1 comments occur in hand-edited input files; numbers are ASCII either way.
        Ok(e.into_bytes().iter().map(|&b| b as char).collect())
    })
}

/// A [`HydroError::Parse`] naming the file and the 1-based line (0: the whole file).
pub(crate) fn parse_error(path: &Path, line: usize, message: impl Into<String>) -> HydroError {
    HydroError::Parse {
        file: path.display().to_string(),
        line,
        message: message.into(),
    }
}

/// Parse a Fortran real: `1.0E+02`, `1.0D+02`, and the exponent-letter-free `0.1234-100`
/// that Fortran writes for three-digit exponents. `None` if not a number.
pub(crate) fn fortran_real(tok: &str) -> Option<f64> {
    let t = tok.trim();
    if t.is_empty() || t.len() > 64 {
        return None;
    }
    if let Ok(v) = t.parse::<f64>() {
        return Some(v);
    }
    let s = t.replace(['D', 'd'], "E");
    if let Ok(v) = s.parse::<f64>() {
        return Some(v);
    }
    // 0.1234-100: a sign after a digit, not after an exponent letter.
    let b = s.as_bytes();
    let pos = (1..b.len()).find(|&i| (b[i] == b'-' || b[i] == b'+') && b[i - 1].is_ascii_digit());
    if let Some(i) = pos {
        let fixed = format!("{}E{}", &s[..i], &s[i..]);
        return fixed.parse().ok();
    }
    None
}

/// A finite real from a token, or a parse error naming `what`.
pub(crate) fn real(path: &Path, line: usize, tok: &str, what: &str) -> Result<f64, HydroError> {
    match fortran_real(tok) {
        Some(v) if v.is_finite() => Ok(v),
        Some(_) => Err(parse_error(
            path,
            line,
            format!("{what}: '{tok}' is not finite"),
        )),
        None => Err(parse_error(
            path,
            line,
            format!("{what}: '{}' is not a number", shorten(tok)),
        )),
    }
}

/// A non-negative integer from a token (Fortran may write `6` or `6.`).
pub(crate) fn count(path: &Path, line: usize, tok: &str, what: &str) -> Result<usize, HydroError> {
    let v = real(path, line, tok, what)?;
    if v < 0.0 || v.fract() != 0.0 || v > 1e9 {
        return Err(parse_error(
            path,
            line,
            format!("{what} = {tok} is not a count (a whole number 0 … 1e9)"),
        ));
    }
    Ok(v as usize)
}

/// At most 40 characters of a token, for error messages.
pub(crate) fn shorten(tok: &str) -> String {
    let s: String = tok.chars().take(40).collect();
    if s.len() < tok.len() {
        format!("{s}…")
    } else {
        s
    }
}

/// The leading numbers of a line (stops at the first token that is not a number, e.g. a
/// `!` comment of NEMOH's input files).
pub(crate) fn leading_numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map_while(|t| fortran_real(t).filter(|v| v.is_finite()))
        .collect()
}

/// One zone of a Tecplot ASCII (`F=POINT`) file.
#[derive(Clone, Debug)]
pub(crate) struct Zone {
    /// The `t="…"` title.
    pub title: String,
    /// 1-based line of the `Zone` header.
    pub line: usize,
    /// Rows of `variables.len()` numbers each, with the 1-based line each row starts on.
    pub rows: Vec<(usize, Vec<f64>)>,
}

/// A Tecplot ASCII file: variable names and zones.
#[derive(Clone, Debug)]
pub(crate) struct Tecplot {
    /// Variable names, in column order.
    pub variables: Vec<String>,
    /// Zones in file order.
    pub zones: Vec<Zone>,
}

fn quoted_strings(s: &str) -> Vec<String> {
    s.split('"')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, x)| x.trim().to_string())
        .collect()
}

fn is_zone_header(s: &str) -> bool {
    s.trim_start()
        .get(..4)
        .is_some_and(|p| p.eq_ignore_ascii_case("zone"))
}

/// Parse a Tecplot ASCII file of `F=POINT` zones, as NEMOH writes them: a `VARIABLES=` list of
/// quoted names (possibly over several lines), then zones `Zone t="…",I= N,F=POINT` each
/// followed by `N` rows of one number per variable (a row may wrap over lines).
pub(crate) fn parse_tecplot(path: &Path, text: &str) -> Result<Tecplot, HydroError> {
    let lines: Vec<&str> = text.lines().collect();
    let mut k = 0;
    let mut variables = Vec::new();
    while k < lines.len() && !is_zone_header(lines[k]) {
        variables.extend(quoted_strings(lines[k]));
        k += 1;
    }
    if variables.is_empty() {
        return Err(parse_error(
            path,
            1,
            "no VARIABLES list of quoted names: not a Tecplot file",
        ));
    }
    let ncols = variables.len();
    let mut zones = Vec::new();
    while k < lines.len() {
        let head = lines[k];
        if head.trim().is_empty() {
            k += 1;
            continue;
        }
        if !is_zone_header(head) {
            return Err(parse_error(
                path,
                k + 1,
                format!("expected a 'Zone' header, found '{}'", shorten(head.trim())),
            ));
        }
        let line = k + 1;
        let title = quoted_strings(head).into_iter().next().unwrap_or_default();
        let upper = head.to_ascii_uppercase();
        let after_title = upper.rsplit('"').next().unwrap_or("");
        let i_tok = after_title
            .split(',')
            .filter_map(|f| f.trim().strip_prefix("I="))
            .map(|v| v.trim())
            .next()
            .ok_or_else(|| parse_error(path, line, "zone header without 'I=' row count"))?;
        let n_rows = count(path, line, i_tok, "zone row count I")?;
        k += 1;
        let mut rows = Vec::new();
        let mut current: Vec<f64> = Vec::new();
        let mut row_line = 0;
        while rows.len() < n_rows {
            if k >= lines.len() || is_zone_header(lines[k]) {
                return Err(parse_error(
                    path,
                    k.min(lines.len()),
                    format!(
                        "zone '{title}' (line {line}) ends after {} of its {n_rows} rows",
                        rows.len()
                    ),
                ));
            }
            for tok in lines[k].split_whitespace() {
                if rows.len() == n_rows {
                    return Err(parse_error(
                        path,
                        k + 1,
                        format!("zone '{title}': numbers left over after its {n_rows} rows"),
                    ));
                }
                if current.is_empty() {
                    row_line = k + 1;
                }
                current.push(real(path, k + 1, tok, &format!("zone '{title}'"))?);
                if current.len() == ncols {
                    rows.push((row_line, std::mem::take(&mut current)));
                }
            }
            k += 1;
        }
        zones.push(Zone { title, line, rows });
    }
    Ok(Tecplot { variables, zones })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_reals() {
        assert_eq!(fortran_real("0.1645624E+03"), Some(164.5624));
        assert_eq!(fortran_real("1.5D-02"), Some(0.015));
        assert_eq!(fortran_real("0.25-100"), Some(0.25e-100));
        assert_eq!(fortran_real("-0.25+101"), Some(-0.25e101));
        assert_eq!(fortran_real("abc"), None);
        assert_eq!(fortran_real("1-"), None);
    }

    #[test]
    fn tecplot_zones_with_wrapped_rows() {
        let p = Path::new("t.tec");
        let text = "VARIABLES=\"w\"\n\"A 1\" \"B 1\"\nZone t=\"one\",I= 2,F=POINT\n1 2\n3\n4 5 6\n";
        let t = parse_tecplot(p, text).unwrap();
        assert_eq!(t.variables.len(), 3);
        assert_eq!(t.zones[0].rows.len(), 2);
        assert_eq!(t.zones[0].rows[1].1, vec![4.0, 5.0, 6.0]);
        let short = "VARIABLES=\"w\" \"a\"\nZone t=\"z\",I= 3,F=POINT\n1 2\n";
        let e = parse_tecplot(p, short).unwrap_err().to_string();
        assert!(e.contains("ends after 1 of its 3 rows"), "{e}");
    }
}
