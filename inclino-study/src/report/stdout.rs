//! The summary printed on stdout.

use std::fmt::Write as _;

use super::cells::{cell, dev_cell, text_table, Align};
use crate::model::{best_w, Line, Outcome};
use crate::peers::Peer;
use crate::study::Method;

/// Whether a line belongs in the short summary: the headline configurations and the peers at
/// their crates' default gains.
fn in_summary(l: &Line) -> bool {
    match l.method {
        Method::Inclino(_, v) => v.headline_name().is_some(),
        Method::Peer(p) => matches!(
            p,
            Peer::Madgwick { beta: 0.1 }
                | Peer::Mahony { kp: 0.5, ki: 0.0 }
                | Peer::AccelOnly
                | Peer::GyroOnly
        ),
    }
}

/// The header of the stdout table, units included.
pub const HEADER: [&str; 10] = [
    "trial",
    "precision",
    "form",
    "options",
    "RMSE moving (°)",
    "max moving (°)",
    "RMSE all (°)",
    "dev vs f64 RMS (°)",
    "dev vs f64 max (°)",
    "fallback (steps)",
];

fn row(l: &Line) -> Vec<String> {
    let mut r = vec![
        l.trial.clone(),
        l.method.precision().to_string(),
        l.method.form().to_string(),
        l.method.options(),
    ];
    match &l.stats {
        Ok(st) => r.extend([
            cell(st.moving.rms(), 3),
            cell(st.moving.max(), 2),
            cell(st.all.rms(), 3),
            st.dev.map_or("–".into(), |d| dev_cell(d.rms())),
            st.dev.map_or("–".into(), |d| dev_cell(d.max())),
            st.fallback_steps.map_or("–".into(), |n| n.to_string()),
        ]),
        Err(e) => r.push(format!("rejected: {e}")),
    }
    r
}

/// The text printed on stdout: the headline configurations and peers (every configuration
/// with `full`), the best wGyro per precision, and the choice per chip.
pub fn table(o: &Outcome, full: bool) -> String {
    let mut rows = Vec::new();
    for t in o.trials() {
        rows.extend(
            o.lines
                .iter()
                .filter(|l| l.trial == t && (full || in_summary(l)))
                .map(row),
        );
    }
    let mut align = vec![Align::Left; 4];
    align.extend([Align::Right; 6]);
    let mut s = text_table(&HEADER, &align, &rows);
    s.push('\n');
    let _ = writeln!(
        s,
        "best wGyro (form A, no trapezoid, rz 0.01) by RMSE over moving rows:"
    );
    for t in o.trials() {
        let dt = o.dt_of(&t).unwrap_or(f64::NAN);
        let parts: Vec<String> = o
            .precisions()
            .into_iter()
            .filter_map(|p| {
                best_w(&o.lines, &t, p).map(|(w, e)| {
                    format!("{} w={w} (tau={:.3} s) {e:.3}°", p.name(), dt * (1.0 + w))
                })
            })
            .collect();
        let _ = writeln!(s, "  {t}: {}", parts.join("; "));
    }
    let trial = o.main_trial();
    let _ = writeln!(
        s,
        "\nchoice per chip (cheapest within {} of the best RMSE moving on {trial}; see the report):",
        super::sections::tolerance_text()
    );
    for c in crate::cost::choices(o, &trial) {
        let _ = writeln!(
            s,
            "  {}: {} {} — {} {} per step, RMSE moving {:.3}° (best {} {}: {:.3}°)",
            c.chip,
            c.pick.precision,
            c.pick.mode,
            super::cells::thousands(c.pick.per_step),
            c.metric,
            c.pick.rmse_deg,
            c.best.precision,
            c.best.mode,
            c.best.rmse_deg
        );
    }
    s
}
