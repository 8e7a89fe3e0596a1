//! The results as data, apart from every presentation: one [`Line`] per method and recording
//! (and pooled), the [`Outcome`] of a whole run, the lookups the report and the plots share,
//! and `results.csv`.

use serde::Serialize;

use crate::configs::{self, Precision, Variant};
use crate::cost::CostTable;
use crate::data::Recording;
use crate::metrics::RunStats;
use crate::study::{JobResult, Method};

/// The header of `results.csv` (scripts read it: keep it as it is).
pub const CSV_HEADER: &str = "trial,precision,form,options,rmse_moving_deg,max_moving_deg,rmse_all_deg,dev_vs_f64_rms_deg,dev_vs_f64_max_deg,fallback_steps";

/// Name of the pooled rows.
pub const POOLED: &str = "all";

/// One line of results: a method on a recording (or pooled).
#[derive(Clone, Debug)]
pub struct Line {
    /// Recording name, or [`POOLED`].
    pub trial: String,
    /// The method, with its configuration as data.
    pub method: Method,
    /// Its statistics, or why it did not run.
    pub stats: Result<RunStats, String>,
}

/// Host time per `update` of one precision and mode, measured by the study.
#[derive(Clone, Debug)]
pub struct HostTiming {
    /// The precision.
    pub precision: Precision,
    /// The mode's name (as in [`configs::harness_modes`]).
    pub mode: &'static str,
    /// Nanoseconds per step, or why it could not be timed.
    pub ns_per_step: Result<f64, String>,
}

/// Everything a report is made from.
pub struct Outcome {
    /// The recordings studied.
    pub recs: Vec<Recording>,
    /// Per-recording lines followed by pooled lines.
    pub lines: Vec<Line>,
    /// Raw job results (for series).
    pub results: Vec<JobResult>,
    /// Inputs used and skipped, for the report.
    pub inputs: Vec<String>,
    /// The command line that produced it.
    pub command: String,
    /// The cost table (measured, or the committed figures).
    pub cost: CostTable,
    /// Host time per step of the harness's modes in every precision studied.
    pub host: Vec<HostTiming>,
    /// The recording the host timings ran over.
    pub host_recording: String,
    /// Worker threads used.
    pub threads: usize,
    /// Seconds spent in the runs.
    pub seconds: f64,
}

/// Builds per-recording and pooled lines from job results (in job order).
pub fn lines(recs: &[Recording], results: &[JobResult]) -> Vec<Line> {
    let mut out: Vec<Line> = results
        .iter()
        .map(|r| Line {
            trial: recs[r.job.rec].name.clone(),
            method: r.job.method,
            stats: r.stats.clone(),
        })
        .collect();
    let pooled_recs: Vec<usize> = (0..recs.len()).filter(|&i| recs[i].pooled).collect();
    if pooled_recs.len() > 1 {
        let mut methods: Vec<Method> = Vec::new();
        for r in results {
            if !methods.contains(&r.job.method) {
                methods.push(r.job.method);
            }
        }
        for m in methods {
            let mut acc = RunStats::default();
            let mut failure = None;
            for r in results
                .iter()
                .filter(|r| r.job.method == m && pooled_recs.contains(&r.job.rec))
            {
                match &r.stats {
                    Ok(s) => acc.merge(s),
                    Err(e) => failure = Some(e.clone()),
                }
            }
            out.push(Line {
                trial: POOLED.into(),
                method: m,
                stats: failure.map_or(Ok(acc), Err),
            });
        }
    }
    out
}

/// One row of `results.csv`; the field names are the header's.
#[derive(Serialize)]
struct CsvRow<'a> {
    trial: &'a str,
    precision: &'a str,
    form: &'a str,
    options: String,
    rmse_moving_deg: String,
    max_moving_deg: String,
    rmse_all_deg: String,
    dev_vs_f64_rms_deg: String,
    dev_vs_f64_max_deg: String,
    fallback_steps: String,
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::new()
    }
}

/// `results.csv` text (csv + serde; header [`CSV_HEADER`]).
pub fn results_csv(lines: &[Line]) -> anyhow::Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for l in lines {
        let st = l.stats.as_ref().ok();
        let dev = st.and_then(|s| s.dev);
        w.serialize(CsvRow {
            trial: &l.trial,
            precision: l.method.precision(),
            form: l.method.form(),
            options: l.method.options(),
            rmse_moving_deg: st.map_or(String::new(), |s| num(s.moving.rms())),
            max_moving_deg: st.map_or(String::new(), |s| num(s.moving.max())),
            rmse_all_deg: st.map_or(String::new(), |s| num(s.all.rms())),
            dev_vs_f64_rms_deg: dev.map_or(String::new(), |d| num(d.rms())),
            dev_vs_f64_max_deg: dev.map_or(String::new(), |d| num(d.max())),
            fallback_steps: st
                .and_then(|s| s.fallback_steps)
                .map_or(String::new(), |n| n.to_string()),
        })?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("results.csv: {e}"))?;
    let text = String::from_utf8(bytes)?;
    if lines.is_empty() {
        return Ok(format!("{CSV_HEADER}\n"));
    }
    Ok(text)
}

/// Looks a line up.
pub fn find<'a>(lines: &'a [Line], trial: &str, method: &Method) -> Option<&'a Line> {
    lines
        .iter()
        .find(|l| l.trial == trial && l.method == *method)
}

/// The statistics of a line, if it ran.
pub fn stats<'a>(lines: &'a [Line], trial: &str, method: &Method) -> Option<&'a RunStats> {
    find(lines, trial, method).and_then(|l| l.stats.as_ref().ok())
}

impl Outcome {
    /// Trials in report order: the recordings, then the pooled rows if any.
    pub fn trials(&self) -> Vec<String> {
        let mut v: Vec<String> = self.recs.iter().map(|r| r.name.clone()).collect();
        if self.lines.iter().any(|l| l.trial == POOLED) {
            v.push(POOLED.into());
        }
        v
    }
    /// The trial the headline numbers come from: pooled if there is more than one recording,
    /// else the only one.
    pub fn main_trial(&self) -> String {
        let t = self.trials();
        if t.iter().any(|t| t == POOLED) {
            POOLED.to_string()
        } else {
            t.into_iter().next().unwrap_or_default()
        }
    }
    /// The precisions that were run, in [`Precision::ALL`] order.
    pub fn precisions(&self) -> Vec<Precision> {
        Precision::ALL
            .into_iter()
            .filter(|p| {
                self.lines
                    .iter()
                    .any(|l| matches!(l.method, Method::Inclino(q, _) if q == *p))
            })
            .collect()
    }
    /// The sample period of a trial (of the first pooled recording for the pooled rows).
    pub fn dt_of(&self, trial: &str) -> Option<f64> {
        self.recs
            .iter()
            .find(|r| r.name == trial)
            .map(|r| r.dt)
            .or_else(|| self.recs.iter().find(|r| r.pooled).map(|r| r.dt))
    }
}

/// The best point of a sweep by RMSE over the moving rows: (parameter, RMSE).
pub fn best_of(
    lines: &[Line],
    trial: &str,
    p: Precision,
    sweep: impl IntoIterator<Item = (f64, Variant)>,
) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    for (w, v) in sweep {
        if let Some(st) = stats(lines, trial, &Method::Inclino(p, v)) {
            let e = st.moving.rms();
            if e.is_finite() && best.is_none_or(|(_, b)| e < b) {
                best = Some((w, e));
            }
        }
    }
    best
}

/// Best weight of the wGyro sweep for a precision and trial: (w, RMSE moving).
pub fn best_w(lines: &[Line], trial: &str, p: Precision) -> Option<(f64, f64)> {
    best_of(lines, trial, p, configs::w_sweep())
}

/// Best time constant of the rotation-mode sweep: (τ in s, RMSE moving).
pub fn best_tau(lines: &[Line], trial: &str, p: Precision) -> Option<(f64, f64)> {
    best_of(lines, trial, p, configs::tau_sweep())
}

/// Saturation counts of a recording: rows where a gyro component exceeds 8 rad/s, rows where
/// an accelerometer component exceeds 8 g (the range of the I4Fxx formats), and the largest
/// magnitudes of each.
pub fn saturation_counts(r: &Recording) -> (usize, usize, f64, f64) {
    let beyond = |f: fn(&crate::data::Row) -> [f64; 3]| {
        r.rows
            .iter()
            .filter(|x| f(x).iter().any(|v| v.abs() > 8.0))
            .count()
    };
    let largest = |f: fn(&crate::data::Row) -> [f64; 3]| {
        r.rows
            .iter()
            .flat_map(f)
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    (
        beyond(|x| x.gyr),
        beyond(|x| x.acc),
        largest(|x| x.gyr),
        largest(|x| x.acc),
    )
}
