//! Result rows shared by the binary and the integration tests: one [`Row`] per measured claim,
//! printed as a text table or as a JSON array (hand-written, no serde).

use std::fmt::Write as _;

/// How a measured value is compared with its threshold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cmp {
    /// value < threshold
    Below(f64),
    /// value > threshold
    Above(f64),
    /// lo ≤ value ≤ hi
    Within(f64, f64),
    /// Reported only (no pass/fail): always passes.
    Info,
}

impl Cmp {
    pub fn holds(&self, v: f64) -> bool {
        match *self {
            Cmp::Below(t) => v < t,
            Cmp::Above(t) => v > t,
            Cmp::Within(lo, hi) => v >= lo && v <= hi,
            Cmp::Info => true,
        }
    }
    /// Human-readable threshold, e.g. `< 0.2` or `in [0.13, 0.26]`.
    pub fn describe(&self) -> String {
        match *self {
            Cmp::Below(t) => format!("< {}", fmt_num(t)),
            Cmp::Above(t) => format!("> {}", fmt_num(t)),
            Cmp::Within(lo, hi) => format!("in [{}, {}]", fmt_num(lo), fmt_num(hi)),
            Cmp::Info => "(info)".into(),
        }
    }
}

/// One measured claim.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// `fig1` or `fig2`.
    pub check: String,
    /// The scheme label (or a pair such as `gsph1-linear/sph`).
    pub scheme: String,
    /// The claim the row tests, in words: the paper's, or a measured property of the scene.
    pub claim: String,
    /// What was measured.
    pub metric: String,
    pub value: f64,
    pub cmp: Cmp,
    pub pass: bool,
}

impl Row {
    pub fn new(
        check: &str,
        scheme: impl Into<String>,
        claim: impl Into<String>,
        metric: impl Into<String>,
        value: f64,
        cmp: Cmp,
    ) -> Self {
        // A NaN value never passes a real comparison.
        let pass = cmp.holds(value) && (value.is_finite() || cmp == Cmp::Info);
        Self {
            check: check.into(),
            scheme: scheme.into(),
            claim: claim.into(),
            metric: metric.into(),
            value,
            cmp,
            pass,
        }
    }
    /// Whether this row is an assertion (not reported-only).
    pub fn asserted(&self) -> bool {
        self.cmp != Cmp::Info
    }
}

/// A compact number: fixed for moderate magnitudes, scientific otherwise.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if !v.is_finite() {
        format!("{v}")
    } else if v.abs() >= 1e-3 && v.abs() < 1e4 {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.3e}")
    }
}

/// The rows as an aligned text table.
pub fn table(rows: &[Row]) -> String {
    let head = [
        "check",
        "scheme",
        "claim",
        "metric",
        "value",
        "threshold",
        "result",
    ];
    let cells: Vec<[String; 7]> = rows
        .iter()
        .map(|r| {
            [
                r.check.clone(),
                r.scheme.clone(),
                r.claim.clone(),
                r.metric.clone(),
                fmt_num(r.value),
                r.cmp.describe(),
                if !r.asserted() {
                    "info".into()
                } else if r.pass {
                    "PASS".into()
                } else {
                    "FAIL".into()
                },
            ]
        })
        .collect();
    let mut w = head.map(|h| h.chars().count());
    for c in &cells {
        for k in 0..7 {
            w[k] = w[k].max(c[k].chars().count());
        }
    }
    let mut out = String::new();
    let line = |out: &mut String, c: &[String]| {
        for k in 0..7 {
            let pad = w[k] - c[k].chars().count();
            if k == 4 {
                let _ = write!(out, "{}{}", " ".repeat(pad), c[k]);
            } else {
                let _ = write!(out, "{}{}", c[k], " ".repeat(pad));
            }
            out.push_str(if k < 6 { " | " } else { "\n" });
        }
    };
    line(&mut out, &head.map(String::from));
    let sep: Vec<String> = w.iter().map(|&n| "-".repeat(n)).collect();
    line(&mut out, &sep);
    for c in &cells {
        line(&mut out, c);
    }
    out
}

fn json_str(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for ch in s.chars() {
        match ch {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            '\t' => o.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn json_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        "null".into()
    }
}

/// The rows as a JSON array of objects with `check, scheme, claim, metric, value, threshold,
/// pass` (and `asserted`).
pub fn json(rows: &[Row]) -> String {
    let mut out = String::from("[\n");
    for (k, r) in rows.iter().enumerate() {
        let _ = writeln!(
            out,
            "  {{\"check\": {}, \"scheme\": {}, \"claim\": {}, \"metric\": {}, \"value\": {}, \
             \"threshold\": {}, \"asserted\": {}, \"pass\": {}}}{}",
            json_str(&r.check),
            json_str(&r.scheme),
            json_str(&r.claim),
            json_str(&r.metric),
            json_num(r.value),
            json_str(&r.cmp.describe()),
            r.asserted(),
            r.pass,
            if k + 1 < rows.len() { "," } else { "" }
        );
    }
    out.push(']');
    out
}

/// Panics with the table of failing rows if any asserted row fails (for the tests).
pub fn assert_all(rows: &[Row]) {
    let failed: Vec<Row> = rows.iter().filter(|r| !r.pass).cloned().collect();
    assert!(
        failed.is_empty(),
        "{} of {} checks failed:\n{}",
        failed.len(),
        rows.len(),
        table(&failed)
    );
}

/// Writes a CSV file: a header line and rows of numbers.
pub fn write_csv(path: &std::path::Path, header: &[&str], rows: &[Vec<f64>]) -> crate::Result<()> {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:.9e}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| crate::Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparisons_and_json() {
        let r = Row::new("fig1", "sph", "c", "m", 0.5, Cmp::Below(0.2));
        assert!(!r.pass);
        let r2 = Row::new("fig1", "sph", "c \"q\"", "m", 0.1, Cmp::Below(0.2));
        assert!(r2.pass);
        assert!(!Row::new("f", "s", "c", "m", f64::NAN, Cmp::Above(0.0)).pass);
        let j = json(&[r, r2]);
        assert!(j.contains("\"pass\": false") && j.contains("\\\"q\\\""));
    }
}
