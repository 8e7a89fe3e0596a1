//! Cells and tables: how numbers are shown, Markdown tables and aligned text tables.

use std::fmt::Write as _;

use crate::metrics::RunStats;

/// A number with `digits` decimals, or "–" when it is not finite.
pub fn cell(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

/// A deviation: 0, scientific below 0.001°, three decimals above.
pub fn dev_cell(x: f64) -> String {
    if !x.is_finite() {
        "–".into()
    } else if x == 0.0 {
        "0".into()
    } else if x < 0.001 {
        format!("{x:.1e}")
    } else {
        format!("{x:.3}")
    }
}

/// A count or figure with thousands separators (no decimals).
pub fn thousands(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let n = x.round() as i64;
    let digits = n.unsigned_abs().to_string();
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    if n < 0 {
        format!("-{out}")
    } else {
        out
    }
}

/// The header of the metric columns.
pub const METRIC_HEADER: [&str; 8] = [
    "RMSE moving (°)",
    "max moving (°)",
    "RMSE all (°)",
    "dev vs f64 RMS (°)",
    "dev vs f64 max (°)",
    "dev median (°)",
    "dev p99 (°)",
    "fallback steps",
];

/// The metric cells of a result (see [`METRIC_HEADER`]).
pub fn metric_cells(stats: Option<&Result<RunStats, String>>) -> Vec<String> {
    match stats {
        Some(Ok(st)) => vec![
            cell(st.moving.rms(), 3),
            cell(st.moving.max(), 2),
            cell(st.all.rms(), 3),
            st.dev.map_or("–".into(), |d| dev_cell(d.rms())),
            st.dev.map_or("–".into(), |d| dev_cell(d.max())),
            st.dev_hist
                .map_or("–".into(), |h| format!("≤ {}", dev_cell(h.quantile(0.5)))),
            st.dev_hist.map_or("–".into(), |h| {
                format!("≤ {}", dev_cell(h.quantile(0.99)))
            }),
            st.fallback_steps.map_or("–".into(), |n| n.to_string()),
        ],
        Some(Err(e)) => {
            let mut v = vec![format!("rejected: {e}")];
            v.extend(std::iter::repeat_n(
                "–".to_string(),
                METRIC_HEADER.len() - 1,
            ));
            v
        }
        None => vec!["–".to_string(); METRIC_HEADER.len()],
    }
}

/// A Markdown table, followed by a blank line.
pub fn md_table<H: AsRef<str>>(out: &mut String, header: &[H], rows: &[Vec<String>]) {
    let h: Vec<&str> = header.iter().map(AsRef::as_ref).collect();
    let _ = writeln!(out, "| {} |", h.join(" | "));
    let _ = writeln!(out, "|{}", h.iter().map(|_| "---|").collect::<String>());
    for r in rows {
        let _ = writeln!(out, "| {} |", r.join(" | "));
    }
    out.push('\n');
}

/// Column alignment of a text table.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text, padded on the right.
    Left,
    /// Numbers, padded on the left.
    Right,
}

/// A plain-text table whose columns are as wide as their widest cell (in characters), so that
/// long labels keep it aligned.
pub fn text_table(header: &[&str], align: &[Align], rows: &[Vec<String>]) -> String {
    let width = |s: &str| s.chars().count();
    let mut w: Vec<usize> = header.iter().map(|h| width(h)).collect();
    for r in rows {
        for (k, c) in r.iter().enumerate() {
            if let Some(x) = w.get_mut(k) {
                *x = (*x).max(width(c));
            }
        }
    }
    let line = |cells: Vec<&str>| -> String {
        let parts: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let pad = " ".repeat(w.get(k).copied().unwrap_or(0).saturating_sub(width(c)));
                match align.get(k) {
                    Some(Align::Right) => format!("{pad}{c}"),
                    _ => format!("{c}{pad}"),
                }
            })
            .collect();
        parts.join("  ").trim_end().to_string()
    };
    let mut s = line(header.to_vec());
    s.push('\n');
    for r in rows {
        s.push_str(&line(r.iter().map(String::as_str).collect()));
        s.push('\n');
    }
    s
}
