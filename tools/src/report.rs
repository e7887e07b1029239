//! The reproduction's written outputs: `report.md` (Markdown, each result beside the paper's) and
//! `results.json` (machine-readable), both written atomically.
//!
//! [`Markdown`] is a small builder for headings, paragraphs, tables and images; it and
//! [`write_json`] write through [`crate::atomic`], so a reader never sees a half-written file.

use std::fmt::Write as _;
use std::path::Path;

use crate::atomic::write_bytes;
use crate::error::ToolError;

/// Serialises `value` as pretty JSON and writes it atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), ToolError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| ToolError::io(path, std::io::Error::other(e)))?;
    text.push('\n');
    write_bytes(path, text.as_bytes())
}

/// A Markdown document built piece by piece.
#[derive(Clone, Debug, Default)]
pub struct Markdown {
    text: String,
}

impl Markdown {
    /// An empty document.
    pub fn new() -> Self {
        Self::default()
    }

    /// A heading of `level` (1 = `#`).
    pub fn heading(&mut self, level: usize, title: &str) -> &mut Self {
        let _ = writeln!(self.text, "{} {}\n", "#".repeat(level.clamp(1, 6)), title);
        self
    }

    /// A paragraph (a blank line after it).
    pub fn paragraph(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.text, "{}\n", text.trim_end());
        self
    }

    /// A bulleted list.
    pub fn bullets<S: AsRef<str>>(&mut self, items: &[S]) -> &mut Self {
        for item in items {
            let _ = writeln!(self.text, "- {}", item.as_ref());
        }
        self.text.push('\n');
        self
    }

    /// A table; `|` in cells is escaped.
    pub fn table<S: AsRef<str>>(&mut self, header: &[&str], rows: &[Vec<S>]) -> &mut Self {
        let esc = |s: &str| s.replace('|', "\\|");
        let _ = writeln!(self.text, "| {} |", header.iter().map(|h| esc(h)).collect::<Vec<_>>().join(" | "));
        let _ = writeln!(self.text, "|{}", "---|".repeat(header.len()));
        for row in rows {
            let _ = writeln!(self.text, "| {} |", row.iter().map(|c| esc(c.as_ref())).collect::<Vec<_>>().join(" | "));
        }
        self.text.push('\n');
        self
    }

    /// An image link to a file relative to the report.
    pub fn image(&mut self, alt: &str, relative_path: &str) -> &mut Self {
        let _ = writeln!(self.text, "![{alt}]({relative_path})\n");
        self
    }

    /// A verbatim block (e.g. a command line).
    pub fn code(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.text, "```\n{}\n```\n", text.trim_end());
        self
    }

    /// The document so far.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// Writes the document atomically.
    pub fn write(&self, path: &Path) -> Result<(), ToolError> {
        write_bytes(path, self.text.as_bytes())
    }
}

/// `p = …` with two significant digits, or `p < 0.0001`.
pub fn p_value(p: f64) -> String {
    if p < 1e-4 {
        "p < 0.0001".into()
    } else {
        let decimals = (1.0 - p.log10().floor()).max(1.0) as usize;
        format!("p = {p:.decimals$}")
    }
}

/// Seconds as the paper writes them: `4m 11s`.
pub fn minutes_seconds(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "—".into();
    }
    let total = seconds.round().max(0.0) as u64;
    format!("{}m {:02}s", total / 60, total % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_table_escapes_pipes() {
        let mut md = Markdown::new();
        md.heading(2, "T").table(&["a", "b"], &[vec!["1|2".to_string(), "3".to_string()]]);
        assert_eq!(md.as_str(), "## T\n\n| a | b |\n|---|---|\n| 1\\|2 | 3 |\n\n");
    }

    #[test]
    fn minutes_seconds_matches_the_paper_style() {
        assert_eq!(minutes_seconds(251.0), "4m 11s");
        assert_eq!(minutes_seconds(578.4), "9m 38s");
        assert_eq!(minutes_seconds(f64::NAN), "—");
    }

    #[test]
    fn a_p_value_keeps_two_significant_digits() {
        assert_eq!(p_value(1.0), "p = 1.0");
        assert_eq!(p_value(0.5), "p = 0.50");
        assert_eq!(p_value(0.0414), "p = 0.041");
        assert_eq!(p_value(0.00296), "p = 0.0030");
        assert_eq!(p_value(3e-6), "p < 0.0001");
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.json");
        write_json(&p, &vec![1, 2]).unwrap();
        write_json(&p, &vec![3]).unwrap();
        let v: Vec<i32> = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        assert_eq!(v, vec![3]);
        let md = dir.path().join("r.md");
        Markdown::new().paragraph("x").write(&md).unwrap();
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
        #[cfg(unix)]
        for path in [p, md] {
            use std::os::unix::fs::PermissionsExt;
            assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o644, "{path:?}");
        }
    }
}
