//! Tables out: CSV files (full precision), Markdown tables and number formatting.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};

/// A table written both as CSV (full precision) and Markdown (rounded).
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of CSV cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these columns.
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Add a row.
    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(
            row.len(),
            self.header.len(),
            "row {row:?} vs header {:?}",
            self.header
        );
        self.rows.push(row);
    }

    /// Write as CSV (RFC 4180 quoting where a cell needs it).
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let mut s = String::new();
        let line = |cells: &[String], s: &mut String| {
            let quoted: Vec<String> = cells
                .iter()
                .map(|c| {
                    if c.contains([',', '"', '\n']) {
                        format!("\"{}\"", c.replace('"', "\"\""))
                    } else {
                        c.clone()
                    }
                })
                .collect();
            s.push_str(&quoted.join(","));
            s.push('\n');
        };
        line(&self.header, &mut s);
        for r in &self.rows {
            line(r, &mut s);
        }
        std::fs::write(path, s).with_context(|| format!("writing {}", path.display()))
    }
}

/// A Markdown table.
pub fn markdown(header: &[String], rows: &[Vec<String>]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| {} |", header.join(" | "));
    let _ = writeln!(
        s,
        "|{}|",
        header.iter().map(|_| "---").collect::<Vec<_>>().join("|")
    );
    for r in rows {
        let _ = writeln!(s, "| {} |", r.join(" | "));
    }
    s
}

/// A number to 3 significant digits, plain where that reads well, else in e-notation.
pub fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return if x.is_nan() {
            "NaN".into()
        } else if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.2e}")
    }
}

/// A number at full precision for CSV.
pub fn full(x: f64) -> String {
    format!("{x:e}")
}

/// An optional number for CSV (empty when absent).
pub fn opt(x: Option<f64>) -> String {
    x.map(full).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formatting() {
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(0.012345), "0.0123");
        assert_eq!(sig(123.45), "123");
        assert_eq!(sig(1.5e-7), "1.50e-7");
        assert_eq!(sig(f64::INFINITY), "∞");
        let mut t = Table::new(&["a", "b"]);
        t.push(vec!["x, y".into(), "say \"hi\"".into()]);
        let p = std::env::temp_dir().join(format!("shutter-bench-csv-{}.csv", std::process::id()));
        t.write_csv(&p).unwrap();
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            "a,b\n\"x, y\",\"say \"\"hi\"\"\"\n"
        );
        let _ = std::fs::remove_file(&p);
    }
}
