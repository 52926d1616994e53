//! What a subcommand returns: a JSON object and its human-readable text.

use serde_json::Value;

/// The result of a subcommand.
#[derive(Debug)]
pub struct Report {
    /// The one JSON object printed under `--json`.
    pub json: Value,
    /// The text printed otherwise.
    pub text: String,
    /// Warnings, always printed on stderr (and under `"warnings"` in the JSON).
    pub warnings: Vec<String>,
}

impl Report {
    /// A report from a JSON object and its text form.
    pub fn new(json: Value, text: String) -> Self {
        Report {
            json,
            text,
            warnings: Vec::new(),
        }
    }

    /// Add a warning.
    pub fn warn(&mut self, w: impl Into<String>) {
        self.warnings.push(w.into());
    }

    /// Print to stdout (JSON or text) and warnings to stderr.
    pub fn print(mut self, json: bool) {
        for w in &self.warnings {
            eprintln!("warning: {w}");
        }
        if json {
            if !self.warnings.is_empty() {
                if let Value::Object(m) = &mut self.json {
                    m.insert("warnings".into(), Value::from(self.warnings.clone()));
                }
            }
            println!("{}", self.json);
        } else {
            print!("{}", self.text);
            if !self.text.ends_with('\n') {
                println!();
            }
        }
    }
}
