//! Where output goes: JSON for machines on stdout (only with `--json`); tables for humans,
//! warnings and progress on stderr.

use std::io::Write;

/// A plain text table with aligned columns.
#[derive(Clone, Debug, Default)]
pub struct Table {
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headers.
    pub fn new<S: AsRef<str>>(headers: &[S]) -> Self {
        Self {
            headers: headers.iter().map(|h| h.as_ref().to_owned()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// Renders the table: the first column left-aligned, the others right-aligned.
    #[must_use]
    pub fn render(&self) -> String {
        let ncol = self.headers.len();
        let mut width: Vec<usize> = self.headers.iter().map(|h| h.chars().count()).collect();
        for r in &self.rows {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |cells: &[String]| {
            let mut s = String::new();
            for (i, w) in width.iter().enumerate().take(ncol) {
                let c = cells.get(i).map_or("", String::as_str);
                if i == 0 {
                    s.push_str(&format!("{c:<w$}"));
                } else {
                    s.push_str(&format!("  {c:>w$}"));
                }
            }
            s.trim_end().to_owned()
        };
        let mut out = line(&self.headers);
        out.push('\n');
        out.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * ncol.saturating_sub(1)));
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }
}

/// The output sink of one command.
#[derive(Clone, Copy, Debug)]
pub struct Out {
    /// Whether `--json` was given.
    pub json: bool,
}

impl Out {
    /// Human-readable text, to stderr.
    pub fn human(&self, text: &str) {
        let mut e = std::io::stderr().lock();
        let _ = e.write_all(text.as_bytes());
        if !text.ends_with('\n') {
            let _ = e.write_all(b"\n");
        }
    }

    /// A warning, to stderr.
    pub fn warn(&self, text: &str) {
        eprintln!("warning: {text}");
    }

    /// The JSON document, to stdout, when `--json` was given.
    pub fn json(&self, value: &serde_json::Value) {
        if self.json {
            let mut o = std::io::stdout().lock();
            let _ = serde_json::to_writer_pretty(&mut o, value);
            let _ = o.write_all(b"\n");
        }
    }
}

/// Formats a number with thousands separators and no decimals, as the paper's tables print.
#[must_use]
pub fn thousands(v: f64) -> String {
    let r = v.round();
    let neg = r < 0.0;
    let digits = format!("{:.0}", r.abs());
    let mut s = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            s.push(',');
        }
        s.push(ch);
    }
    if neg { format!("-{s}") } else { s }
}

/// Formats with `n` significant digits.
#[must_use]
pub fn sig(v: f64, n: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (n as i32 - 1 - mag).max(0) as usize;
    if !(-3..6).contains(&mag) {
        format!("{:.*e}", n.saturating_sub(1), v)
    } else {
        format!("{v:.decimals$}")
    }
}

/// Rounds to `n` significant digits.
#[must_use]
pub fn round_sig(v: f64, n: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let mag = v.abs().log10().floor() as i32;
    let f = 10f64.powi(n - 1 - mag);
    (v * f).round() / f
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    #[test]
    fn formats() {
        assert_eq!(thousands(312_608.7), "312,609");
        assert_eq!(thousands(-1_352.7), "-1,353");
        assert_eq!(thousands(0.0), "0");
        assert_eq!(sig(15_030.4, 3), "15030");
        assert_eq!(sig(7.273e6, 3), "7.27e6");
        assert_eq!(round_sig(15_666.0, 3), 15_700.0);
        assert_eq!(round_sig(7.273e6, 3), 7.27e6);
    }
}
