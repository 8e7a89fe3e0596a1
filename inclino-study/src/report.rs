//! Tables: the stdout summary, `results.csv`, the Markdown report, and the cost join.

use std::fmt::Write as _;
use std::path::Path;

use crate::configs::{Precision, Variant, TAU_SWEEP, W_SWEEP};
use crate::data::Recording;
use crate::metrics::RunStats;
use crate::study::{JobResult, Method};

/// The header of `results.csv` (fixed by issue 5).
pub const CSV_HEADER: &str = "trial,precision,form,options,rmse_moving_deg,max_moving_deg,rmse_all_deg,dev_vs_f64_rms_deg,dev_vs_f64_max_deg,fallback_steps";

/// Name of the pooled rows.
pub const POOLED: &str = "all";

/// One line of results: a method on a recording (or pooled).
#[derive(Clone, Debug)]
pub struct Line {
    /// Recording name, or [`POOLED`].
    pub trial: String,
    /// The method.
    pub method: Method,
    /// Its statistics, or why it did not run.
    pub stats: Result<RunStats, String>,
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
    /// The cost table, if found.
    pub cost: CostTable,
    /// Worker threads used, and the wall time of the runs.
    pub threads: usize,
    /// Seconds spent in the runs.
    pub seconds: f64,
}

/// `target/cost/cost.csv` as read (or why not).
#[derive(Clone, Debug, Default)]
pub struct CostTable {
    /// Path looked at.
    pub path: String,
    /// Rows: chip, precision, mode, metric, per_step, flash_bytes, ram_bytes.
    pub rows: Vec<[String; 7]>,
    /// Why there are no rows, if there are none.
    pub missing: Option<String>,
}

/// The cost-table header the MCU harness writes.
pub const COST_HEADER: &str = "chip,precision,mode,metric,per_step,flash_bytes,ram_bytes";

/// Reads the cost table; a missing or malformed file is reported, not an error.
pub fn read_cost(path: &Path) -> CostTable {
    let mut t = CostTable {
        path: path.display().to_string(),
        ..CostTable::default()
    };
    let text = match std::fs::read_to_string(path) {
        Ok(s) => s,
        Err(e) => {
            t.missing = Some(format!("not found ({e})"));
            return t;
        }
    };
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("").trim();
    if header != COST_HEADER {
        t.missing = Some(format!(
            "unexpected header {header:?} (expected {COST_HEADER:?})"
        ));
        return t;
    }
    for l in lines.filter(|l| !l.trim().is_empty()) {
        let c: Vec<&str> = l.split(',').map(str::trim).collect();
        if c.len() == 7 {
            t.rows.push([0, 1, 2, 3, 4, 5, 6].map(|i| c[i].to_owned()));
        }
    }
    if t.rows.is_empty() {
        t.missing = Some("no rows".into());
    }
    t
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

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::new()
    }
}

fn opt_num(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}

/// `results.csv` text.
pub fn results_csv(lines: &[Line]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for l in lines {
        let (a, b, c, d, e, f) = match &l.stats {
            Ok(st) => (
                num(st.moving.rms()),
                num(st.moving.max()),
                num(st.all.rms()),
                opt_num(st.dev.map(|d| d.rms())),
                opt_num(st.dev.map(|d| d.max())),
                st.fallback_steps.map_or(String::new(), |n| n.to_string()),
            ),
            Err(_) => Default::default(),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{a},{b},{c},{d},{e},{f}",
            l.trial,
            l.method.precision(),
            l.method.form(),
            l.method.options()
        );
    }
    s
}

/// Looks a line up.
pub fn find<'a>(lines: &'a [Line], trial: &str, method: &Method) -> Option<&'a Line> {
    lines
        .iter()
        .find(|l| l.trial == trial && l.method == *method)
}

fn cell(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

/// Markdown row cells for a line: RMSE moving, max moving, RMSE all, dev RMS, dev max,
/// fallback steps.
fn metric_cells(l: Option<&Line>) -> Vec<String> {
    match l.map(|l| &l.stats) {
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

fn dev_cell(x: f64) -> String {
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

fn md_table(out: &mut String, header: &[&str], rows: &[Vec<String>]) {
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let _ = writeln!(
        out,
        "|{}",
        header.iter().map(|_| "---|").collect::<String>()
    );
    for r in rows {
        let _ = writeln!(out, "| {} |", r.join(" | "));
    }
    out.push('\n');
}

const METRIC_HEADER: [&str; 8] = [
    "RMSE moving (°)",
    "max moving (°)",
    "RMSE all (°)",
    "dev vs f64 RMS (°)",
    "dev vs f64 max (°)",
    "dev median (°)",
    "dev p99 (°)",
    "fallback steps",
];

/// Trials in report order: the recordings, then the pooled rows if any.
fn trials(o: &Outcome) -> Vec<String> {
    let mut v: Vec<String> = o.recs.iter().map(|r| r.name.clone()).collect();
    if o.lines.iter().any(|l| l.trial == POOLED) {
        v.push(POOLED.into());
    }
    v
}

fn precisions_in(o: &Outcome) -> Vec<Precision> {
    Precision::ALL
        .into_iter()
        .filter(|p| {
            o.lines
                .iter()
                .any(|l| matches!(l.method, Method::Inclino(q, _) if q == *p))
        })
        .collect()
}

/// The headline configurations: the article's method in both forms, and the rotation mode
/// as `Config::rotation()` tunes it.
fn headline_variants() -> [Variant; 3] {
    [
        Variant::article(),
        Variant::article_cotsec(),
        Variant::rotation_tuned(),
    ]
}

fn article_table(o: &Outcome, trial: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for v in headline_variants() {
        for p in precisions_in(o) {
            let m = Method::Inclino(p, v);
            let mut r = vec![p.name().to_string(), v.form_label().to_string()];
            r.extend(metric_cells(find(&o.lines, trial, &m)));
            rows.push(r);
        }
    }
    rows
}

fn peer_table(o: &Outcome, trial: &str) -> Vec<Vec<String>> {
    o.lines
        .iter()
        .filter(|l| l.trial == trial && matches!(l.method, Method::Peer(_)))
        .map(|l| {
            let mut r = vec![l.method.form().to_string(), l.method.options()];
            let c = metric_cells(Some(l));
            r.extend(c.into_iter().take(3));
            r
        })
        .collect()
}

/// Best weight of the sweep for a precision and trial: (w, RMSE moving).
pub fn best_w(lines: &[Line], trial: &str, p: Precision) -> Option<(f64, f64)> {
    best_of(
        lines,
        trial,
        p,
        W_SWEEP.map(|w| (w, Variant::article().with_w(w))),
    )
}

/// Best time constant of the rotation-mode sweep: (τ in s, RMSE moving).
pub fn best_tau(lines: &[Line], trial: &str, p: Precision) -> Option<(f64, f64)> {
    best_of(
        lines,
        trial,
        p,
        TAU_SWEEP.map(|t| (t, Variant::rotation_plain().with_tau(t))),
    )
}

fn best_of<const N: usize>(
    lines: &[Line],
    trial: &str,
    p: Precision,
    sweep: [(f64, Variant); N],
) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    for (w, v) in sweep {
        let m = Method::Inclino(p, v);
        if let Some(Line { stats: Ok(st), .. }) = find(lines, trial, &m) {
            let e = st.moving.rms();
            if e.is_finite() && best.is_none_or(|(_, b)| e < b) {
                best = Some((w, e));
            }
        }
    }
    best
}

fn dt_of(o: &Outcome, trial: &str) -> Option<f64> {
    o.recs
        .iter()
        .find(|r| r.name == trial)
        .map(|r| r.dt)
        .or_else(|| o.recs.iter().find(|r| r.pooled).map(|r| r.dt))
}

/// The text table printed on stdout (the article configuration, peers, best wGyro).
pub fn stdout_table(o: &Outcome, full: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:<44} {:<7} {:<15} {:<22} {:>9} {:>8} {:>9} {:>10} {:>10} {:>8}",
        "trial",
        "prec",
        "form",
        "options",
        "rmse_mov",
        "max_mov",
        "rmse_all",
        "dev_rms",
        "dev_max",
        "fallback"
    );
    let show = |l: &Line| -> bool {
        full || match l.method {
            Method::Inclino(_, v) => headline_variants().contains(&v),
            Method::Peer(p) => matches!(
                p,
                crate::peers::Peer::Madgwick { beta: 0.1 }
                    | crate::peers::Peer::Mahony { kp: 0.5, ki: 0.0 }
                    | crate::peers::Peer::AccelOnly
                    | crate::peers::Peer::GyroOnly
            ),
        }
    };
    for t in trials(o) {
        for l in o.lines.iter().filter(|l| l.trial == t && show(l)) {
            let c = match &l.stats {
                Ok(st) => format!(
                    "{:>9} {:>8} {:>9} {:>10} {:>10} {:>8}",
                    cell(st.moving.rms(), 3),
                    cell(st.moving.max(), 2),
                    cell(st.all.rms(), 3),
                    st.dev.map_or("-".into(), |d| dev_cell(d.rms())),
                    st.dev.map_or("-".into(), |d| dev_cell(d.max())),
                    st.fallback_steps.map_or("-".into(), |n| n.to_string())
                ),
                Err(e) => format!("rejected: {e}"),
            };
            let _ = writeln!(
                s,
                "{:<44} {:<7} {:<15} {:<22} {c}",
                l.trial,
                l.method.precision(),
                l.method.form(),
                l.method.options()
            );
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "best wGyro (form A, no trapezoid, rz 0.01) by RMSE over moving rows:"
    );
    for t in trials(o) {
        let dt = dt_of(o, &t).unwrap_or(f64::NAN);
        let mut parts = Vec::new();
        for p in precisions_in(o) {
            if let Some((w, e)) = best_w(&o.lines, &t, p) {
                parts.push(format!(
                    "{} w={w} (tau={:.3} s) {e:.3}°",
                    p.name(),
                    dt * (1.0 + w)
                ));
            }
        }
        let _ = writeln!(s, "  {t}: {}", parts.join("; "));
    }
    s
}

/// The saturation counts of a recording: rows where a gyro component exceeds 8 rad/s, and
/// where an accelerometer component exceeds 8 g (the range of the I4Fxx formats).
pub fn saturation_counts(r: &Recording) -> (usize, usize, f64, f64) {
    let gy = r
        .rows
        .iter()
        .filter(|x| x.gyr.iter().any(|v| v.abs() > 8.0))
        .count();
    let ac = r
        .rows
        .iter()
        .filter(|x| x.acc.iter().any(|v| v.abs() > 8.0))
        .count();
    let gmax = r
        .rows
        .iter()
        .flat_map(|x| x.gyr)
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let amax = r
        .rows
        .iter()
        .flat_map(|x| x.acc)
        .fold(0.0f64, |m, v| m.max(v.abs()));
    (gy, ac, gmax, amax)
}

/// The cost rows that time a whole estimator step, each with the accuracy of the same
/// method on `trial`; and the number of rows left out (single primitives).
fn cost_rows(o: &Outcome, trial: &str) -> (Vec<Vec<String>>, usize) {
    let mut rows = Vec::new();
    let mut skipped = 0;
    for c in &o.cost.rows {
        let mode = c[2].as_str();
        let precision = c[1]
            .split('+')
            .next()
            .and_then(crate::configs::parse_precision);
        let variant = if mode.contains("Config::rotation()") {
            Some(Variant::rotation_tuned())
        } else if mode.eq_ignore_ascii_case("rotation") {
            Some(Variant::rotation_plain())
        } else if mode.contains("CotSec") {
            Some(Variant::article_cotsec())
        } else if mode.contains("SinTan") {
            Some(Variant::article())
        } else {
            None
        };
        let method = if let Some(v) = variant {
            precision.map(|p| Method::Inclino(p, v))
        } else if mode.contains("Madgwick") {
            Some(Method::Peer(crate::peers::Peer::Madgwick { beta: 0.1 }))
        } else if mode.contains("Mahony") {
            Some(Method::Peer(crate::peers::Peer::Mahony {
                kp: 0.5,
                ki: 0.0,
            }))
        } else {
            None
        };
        let Some(method) = method else {
            skipped += 1;
            continue;
        };
        let (e, d) = match find(&o.lines, trial, &method).map(|l| &l.stats) {
            Some(Ok(st)) => (
                cell(st.moving.rms(), 3),
                match (method, st.dev) {
                    (Method::Peer(_), _) => "–".into(),
                    (_, Some(d)) => dev_cell(d.rms()),
                    (_, None) => "0 (reference)".into(),
                },
            ),
            _ => ("–".into(), "–".into()),
        };
        let mut r = c.to_vec();
        r.push(e);
        r.push(d);
        rows.push(r);
    }
    (rows, skipped)
}

/// The headline table: the article configuration against the best wGyro and the peers, on
/// the pooled rows (or the only recording).
fn summary(s: &mut String, o: &Outcome) {
    let tr = trials(o);
    let t = if tr.iter().any(|t| t == POOLED) {
        POOLED.to_string()
    } else {
        tr.first().cloned().unwrap_or_default()
    };
    let _ = writeln!(s, "## Summary ({t})\n");
    let _ = writeln!(
        s,
        "`Config::rotation()` was tuned on these same five BROAD trials (docs/BEYOND.md), so \
         its numbers here are in-sample; so are the best values of the sweeps.\n"
    );
    let dt = dt_of(o, &t).unwrap_or(f64::NAN);
    let mut rows = Vec::new();
    let mut push = |name: String, params: String, l: Option<&Line>| {
        let (a, b) = match l.map(|l| &l.stats) {
            Some(Ok(st)) => (cell(st.moving.rms(), 3), cell(st.all.rms(), 3)),
            _ => ("–".into(), "–".into()),
        };
        rows.push(vec![name, params, a, b]);
    };
    for p in precisions_in(o) {
        push(
            format!("inclino {}", p.name()),
            format!("{} (article)", Variant::article().options()),
            find(&o.lines, &t, &Method::Inclino(p, Variant::article())),
        );
        if let Some((w, _)) = best_w(&o.lines, &t, p) {
            let v = Variant::article().with_w(w);
            push(
                format!("inclino {}", p.name()),
                format!(
                    "{} (best of the sweep, τ = {:.3} s)",
                    v.options(),
                    dt * (1.0 + w)
                ),
                find(&o.lines, &t, &Method::Inclino(p, v)),
            );
        }
    }
    for p in precisions_in(o) {
        let r = Variant::rotation_plain();
        push(
            format!("inclino {}", p.name()),
            format!("mode=rotation {}", r.options()),
            find(&o.lines, &t, &Method::Inclino(p, r)),
        );
        if let Some((tau, _)) = best_tau(&o.lines, &t, p) {
            let v = r.with_tau(tau);
            push(
                format!("inclino {}", p.name()),
                format!("mode=rotation {} (best of the τ sweep)", v.options()),
                find(&o.lines, &t, &Method::Inclino(p, v)),
            );
        }
        let v = Variant::rotation_tuned();
        push(
            format!("inclino {}", p.name()),
            format!("mode=rotation {}", v.options()),
            find(&o.lines, &t, &Method::Inclino(p, v)),
        );
    }
    for peer in crate::study::peers() {
        let l = find(&o.lines, &t, &Method::Peer(peer));
        push(peer.name().to_string(), peer.options(), l);
    }
    md_table(
        s,
        &["method", "parameters", "RMSE moving (°)", "RMSE all (°)"],
        &rows,
    );
}

/// The Markdown report. `plots_rel` is the directory of the plots relative to the report
/// (None: no plots written).
pub fn markdown(o: &Outcome, plots_rel: Option<&str>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# inclino accuracy study\n");
    let _ = writeln!(
        s,
        "Generated by `inclino-study` from a real run; do not edit by hand. Regenerate with:\n\n```sh\n{}\n```\n",
        o.command
    );
    let _ = writeln!(
        s,
        "{} runs on {} worker threads, {:.1} s.\n",
        o.results.len(),
        o.threads,
        o.seconds
    );
    let _ = writeln!(s, "## Inputs\n");
    for i in &o.inputs {
        let _ = writeln!(s, "- {i}");
    }
    let _ = writeln!(s);
    md_table(
        &mut s,
        &[
            "recording",
            "rows",
            "with truth",
            "moving with truth",
            "dt (s)",
            "max abs gyr (rad/s)",
            "rows with a gyr component beyond ±8 rad/s",
            "max abs acc (g)",
            "rows with an acc component beyond ±8 g",
        ],
        &o.recs
            .iter()
            .map(|r| {
                let (gy, ac, gmax, amax) = saturation_counts(r);
                vec![
                    r.name.clone(),
                    r.rows.len().to_string(),
                    r.rows_with_truth().to_string(),
                    r.moving_rows_with_truth().to_string(),
                    format!("{:.7}", r.dt),
                    format!("{gmax:.2}"),
                    gy.to_string(),
                    format!("{amax:.2}"),
                    ac.to_string(),
                ]
            })
            .collect::<Vec<_>>(),
    );
    if o.recs
        .iter()
        .any(|r| r.name.starts_with("08") || r.name.contains("excerpt"))
    {
        let _ = writeln!(
            s,
            "The I4F28 and I4F12 formats hold ±8: accelerometer and gyro components beyond ±8 g and \
             ±8 rad/s saturate on conversion (`Scalar::from_f64` saturates). The rows counted above \
             are where that happens; the tables below measure what it does.\n"
        );
    }
    summary(&mut s, o);
    if let Some(rel) = plots_rel {
        let _ = writeln!(s, "## Plots\n");
        let _ = writeln!(
            s,
            "![RMSE over moving rows against precision]({rel}/error_vs_precision.svg)\n\n\
             ![Deviation from f64 against precision]({rel}/deviation_vs_precision.svg)\n\n\
             ![wGyro sweep, f64]({rel}/wgyro_sweep.svg)\n\n\
             Error over time (each point the largest error in its bucket): the article's \
             configuration in f64, `Config::rotation()` in every precision, and the peers.\n"
        );
        for r in &o.recs {
            let _ = writeln!(
                s,
                "![Error over time, {}]({rel}/{})\n",
                r.name,
                crate::plot::time_plot_name(&r.name)
            );
        }
    }
    let _ = writeln!(s, "## What is measured\n");
    let _ = writeln!(
        s,
        "- **Inclination error**: the angle between the estimated up vector (`Output::rest`) and the \
         ground-truth up (`gt_up`), computed as atan2(‖a×b‖, a·b), in degrees. *RMSE moving* and \
         *max moving* are over the rows with moving = 1 and truth; *RMSE all* over every row with \
         truth. An estimate that is not a finite direction would count as 180°.\n\
         - **dev vs f64**: the angle between a precision's estimate and the f64 estimate of the same \
         configuration, on every row (RMS and max, degrees): pure numeric error, independent of \
         the truth. Its median and 99th percentile come from a log-scale histogram (20 bins \
         per decade) and are given as the upper edge of their bin (at most 12 % high).\n\
         - **fallback steps**: steps where the estimator took the Rz ≈ 0 fallback \
         (`Output::fallback`).\n\
         - Every estimator, inclino and the peers alike, starts from the first accelerometer \
         sample's direction; the accelerometer is given in g (BROAD's m/s² / 9.80665), the gyro \
         in rad/s, with inclino's default axis map RateAxz = −gyr_y, RateAyz = +gyr_x.\n\
         - Configurations: every precision ({}; I8F24 and I6F10 are not among the issue's \
         formats: they are measured beside them because BROAD's gyro rates exceed the ±8 rad/s \
         of I4F28 and I4F12) × every line of the grid (the article's method in form A = SinTan \
         and form B = CotSec × trapezoid off/on × fallback threshold rz 0.01/0.1 at wGyro 10; \
         the later options; the rotation mode up to `Config::rotation()`), a wGyro sweep ({}) \
         in the article's configuration and a τ sweep ({} s) in the plain rotation mode. \
         *all* rows pool the squared errors of every recording {}.\n",
        precisions_in(o)
            .iter()
            .map(|p| p.name())
            .collect::<Vec<_>>()
            .join(", "),
        W_SWEEP.map(|w| w.to_string()).join(", "),
        TAU_SWEEP.map(|w| w.to_string()).join(", "),
        if o.recs.iter().any(|r| !r.pooled) {
            "except the embedded excerpt (it is part of trial 08, already counted)"
        } else {
            "studied"
        }
    );

    let tr = trials(o);
    let mut header = vec!["precision", "form"];
    header.extend(METRIC_HEADER);
    if tr.iter().any(|t| t == POOLED) {
        let _ = writeln!(
            s,
            "## Overall (pooled): the article's configuration (wGyro 10, no trapezoid, rz 0.01) \
             and `Config::rotation()`\n"
        );
        md_table(&mut s, &header, &article_table(o, POOLED));
    }
    let _ = writeln!(s, "## Where the deviation from f64 is\n");
    let _ = writeln!(
        s,
        "Rows whose estimate is more than 1° from the f64 estimate of the same configuration \
         (article configuration), and the share of them where the f64 estimate has abs(Rz) < 0.1, \
         i.e. the sensor's z axis within about 6° of horizontal: there the article's angles \
         atan2(Rx, Rz) and atan2(Ry, Rz) are ill-conditioned, the fallback switches on and off, \
         and a rounding difference can send a run down the other branch, after which the two \
         runs differ until the accelerometer pulls them together again. The last column counts \
         the rows within 1 s after a gyro component beyond ±8 rad/s, the range of I4F28 and \
         I4F12, where those formats saturate the rate (the rotation mode has no such branch: \
         most of its large deviations in I4F28 and I4F12 follow a saturated rate, the rest \
         are the slower recovery after it).\n"
    );
    let mut rows = Vec::new();
    let dev_trials: Vec<String> = if tr.iter().any(|t| t == POOLED) {
        vec![POOLED.to_string()]
    } else {
        tr.clone()
    };
    for t in &dev_trials {
        for p in precisions_in(o)
            .into_iter()
            .filter(|p| *p != Precision::F64)
        {
            for v in headline_variants() {
                let m = Method::Inclino(p, v);
                if let Some(Line { stats: Ok(st), .. }) = find(&o.lines, t, &m) {
                    let n = st.dev.map_or(0, |d| d.n);
                    let share = if st.dev_over_1deg > 0 {
                        format!(
                            "{:.0} %",
                            100.0 * st.dev_over_1deg_near_horizontal as f64
                                / st.dev_over_1deg as f64
                        )
                    } else {
                        "–".into()
                    };
                    let sat = if st.dev_over_1deg > 0 {
                        format!(
                            "{:.0} %",
                            100.0 * st.dev_over_1deg_after_saturation as f64
                                / st.dev_over_1deg as f64
                        )
                    } else {
                        "–".into()
                    };
                    rows.push(vec![
                        t.clone(),
                        p.name().into(),
                        v.form_label().into(),
                        format!(
                            "{} of {n} ({:.2} %)",
                            st.dev_over_1deg,
                            100.0 * st.dev_over_1deg as f64 / n.max(1) as f64
                        ),
                        share,
                        sat,
                    ]);
                }
            }
        }
    }
    md_table(
        &mut s,
        &[
            "recording",
            "precision",
            "form",
            "rows > 1° from f64",
            "of which abs(Rz) < 0.1",
            "of which ≤ 1 s after a gyro component beyond ±8 rad/s",
        ],
        &rows,
    );
    let _ = writeln!(
        s,
        "## Per recording: the article's configuration and `Config::rotation()`\n"
    );
    for t in tr.iter().filter(|t| *t != POOLED) {
        let _ = writeln!(s, "### {t}\n");
        md_table(&mut s, &header, &article_table(o, t));
    }

    let _ = writeln!(s, "## Peers (f64), same metric\n");
    let _ = writeln!(
        s,
        "Madgwick and Mahony from the `ahrs` crate (0.8, `update_imu`, sample period = the \
         recording's; the crate's defaults are beta 0.1 and kp 0.5, ki 0), started from the first \
         accelerometer direction; a zero accelerometer sample falls back to `update_gyro`. \
         *accel-only*: the normalised accelerometer. *gyro-only*: exact integration of \
         dR/dt = −ω × R from the first accelerometer direction.\n"
    );
    for t in &tr {
        let _ = writeln!(s, "### {t}\n");
        md_table(
            &mut s,
            &[
                "method",
                "parameters",
                "RMSE moving (°)",
                "max moving (°)",
                "RMSE all (°)",
            ],
            &peer_table(o, t),
        );
    }

    let _ = writeln!(s, "## Every configuration of the grid\n");
    let opt_trial = if tr.iter().any(|t| t == POOLED) {
        POOLED.to_string()
    } else {
        tr.first().cloned().unwrap_or_default()
    };
    let _ = writeln!(
        s,
        "Recording: {opt_trial}. The article's method in both forms with and without the \
         trapezoid rule and at two fallback thresholds; the later options on the article's \
         method (gyro bias estimation, accelerometer gating, the weight as a time constant); \
         the rotation mode from plain (wGyro 10, nothing else) to `Config::rotation()`.\n"
    );
    let mut rows = Vec::new();
    for p in precisions_in(o) {
        for v in crate::configs::grid() {
            let m = Method::Inclino(p, v);
            let mut r = vec![p.name().to_string(), v.form_label().into(), v.options()];
            r.extend(metric_cells(find(&o.lines, &opt_trial, &m)));
            rows.push(r);
        }
    }
    let mut h = vec!["precision", "form", "options"];
    h.extend(METRIC_HEADER);
    md_table(&mut s, &h, &rows);

    let _ = writeln!(s, "## wGyro sweep\n");
    let _ = writeln!(
        s,
        "Form A, no trapezoid, rz 0.01. Best weight by RMSE over the moving rows, with the \
         equivalent time constant τ = dt·(1 + wGyro), and the RMSE at the article's wGyro 10.\n"
    );
    let mut h: Vec<String> = vec!["recording".into()];
    h.extend(precisions_in(o).iter().map(|p| p.name().to_string()));
    let mut rows = Vec::new();
    for t in &tr {
        let dt = dt_of(o, t).unwrap_or(f64::NAN);
        let mut r = vec![t.clone()];
        for p in precisions_in(o) {
            let at10 = find(&o.lines, t, &Method::Inclino(p, Variant::article()))
                .and_then(|l| l.stats.as_ref().ok())
                .map_or(f64::NAN, |st| st.moving.rms());
            r.push(match best_w(&o.lines, t, p) {
                Some((w, e)) => format!(
                    "w = {w} (τ = {:.3} s): {e:.3}° (at w = 10: {})",
                    dt * (1.0 + w),
                    cell(at10, 3)
                ),
                None => "–".into(),
            });
        }
        rows.push(r);
    }
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    md_table(&mut s, &hr, &rows);
    let _ = writeln!(s, "RMSE over moving rows (°) against wGyro:\n");
    for p in precisions_in(o) {
        let _ = writeln!(s, "{}:\n", p.name());
        let mut h: Vec<String> = vec!["wGyro".into(), "τ (s)".into()];
        h.extend(tr.iter().cloned());
        let dt = o.recs.first().map_or(f64::NAN, |r| r.dt);
        let rows: Vec<Vec<String>> = W_SWEEP
            .iter()
            .map(|&w| {
                let mut r = vec![w.to_string(), format!("{:.4}", dt * (1.0 + w))];
                for t in &tr {
                    let l = find(
                        &o.lines,
                        t,
                        &Method::Inclino(p, Variant::article().with_w(w)),
                    );
                    r.push(match l.map(|l| &l.stats) {
                        Some(Ok(st)) => cell(st.moving.rms(), 3),
                        Some(Err(e)) => format!("rejected: {e}"),
                        None => "–".into(),
                    });
                }
                r
            })
            .collect();
        let hr: Vec<&str> = h.iter().map(String::as_str).collect();
        md_table(&mut s, &hr, &rows);
    }

    let _ = writeln!(s, "## Rotation mode: time-constant sweep\n");
    let _ = writeln!(
        s,
        "The rotation mode with nothing else on, the weight given as a time constant τ \
         (`Config::time_constant_s`; wGyro = τ/dt − 1). Best τ by RMSE over the moving rows, \
         and the RMSE of `Config::rotation()` beside it.\n"
    );
    let mut h: Vec<String> = vec!["recording".into()];
    h.extend(precisions_in(o).iter().map(|p| p.name().to_string()));
    let mut rows = Vec::new();
    for t in &tr {
        let mut r = vec![t.clone()];
        for p in precisions_in(o) {
            let tuned = find(&o.lines, t, &Method::Inclino(p, Variant::rotation_tuned()))
                .and_then(|l| l.stats.as_ref().ok())
                .map_or(f64::NAN, |st| st.moving.rms());
            r.push(match best_tau(&o.lines, t, p) {
                Some((tau, e)) => format!(
                    "τ = {tau} s: {e:.3}° (Config::rotation(): {})",
                    cell(tuned, 3)
                ),
                None => "–".into(),
            });
        }
        rows.push(r);
    }
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    md_table(&mut s, &hr, &rows);
    let _ = writeln!(s, "RMSE over moving rows (°) against τ, f64:\n");
    let mut h: Vec<String> = vec!["τ (s)".into()];
    h.extend(tr.iter().cloned());
    let rows: Vec<Vec<String>> = TAU_SWEEP
        .iter()
        .map(|&tau| {
            let mut r = vec![tau.to_string()];
            for t in &tr {
                let l = find(
                    &o.lines,
                    t,
                    &Method::Inclino(Precision::F64, Variant::rotation_plain().with_tau(tau)),
                );
                r.push(match l.map(|l| &l.stats) {
                    Some(Ok(st)) => cell(st.moving.rms(), 3),
                    Some(Err(e)) => format!("rejected: {e}"),
                    None => "–".into(),
                });
            }
            r
        })
        .collect();
    let hr: Vec<&str> = h.iter().map(String::as_str).collect();
    md_table(&mut s, &hr, &rows);

    let _ = writeln!(s, "## Accuracy beside cost\n");
    let acc_trial = if tr.iter().any(|t| t == POOLED) {
        POOLED.to_string()
    } else {
        tr.first().cloned().unwrap_or_default()
    };
    match &o.cost.missing {
        Some(why) => {
            let _ = writeln!(
                s,
                "No cost data: `{}` {why}. Run the MCU cycle harness (mcu/) to produce it, then rerun \
                 this command to see cycles per step beside accuracy.\n",
                o.cost.path
            );
        }
        None => {
            let _ = writeln!(
                s,
                "Cost from `{}` (the MCU cycle harness), accuracy on {acc_trial}: mode \
                 `article SinTan` / `article CotSec` = the article's configuration in that form, \
                 `rotation` = the plain rotation mode (wGyro 10, nothing else on), \
                 `Config::rotation()` = the tuned rotation mode.\n",
                o.cost.path
            );
            let (rows, skipped) = cost_rows(o, &acc_trial);
            if skipped > 0 {
                let _ = writeln!(
                    s,
                    "{skipped} rows of the cost table time single primitives (`prim: ...`) and have \
                     no accuracy of their own; they are left out here. Peers are joined with \
                     the study's f64 run at the crate's default gains (Madgwick beta 0.1, Mahony \
                     kp 0.5, ki 0); the harness runs them in f32. A precision such as \
                     `f32+avr-libc` is joined with the accuracy of `f32`.\n"
                );
            }
            md_table(
                &mut s,
                &[
                    "chip",
                    "precision",
                    "mode",
                    "metric",
                    "per step",
                    "flash (B)",
                    "RAM (B)",
                    "RMSE moving (°)",
                    "dev vs f64 RMS (°)",
                ],
                &rows,
            );
        }
    }

    let _ = writeln!(
        s,
        "All numbers of every configuration are in `results.csv` (header `{CSV_HEADER}`).\n"
    );
    let _ = writeln!(
        s,
        "Data: BROAD, the Berlin Robust Orientation Estimation Assessment Dataset: D. Laidig, \
         M. Caruso, A. Cereatti, T. Seel, \"BROAD—A Benchmark for Robust Inertial Orientation \
         Estimation\", Data 6(7):72, 2021, doi:10.3390/data6070072, CC-BY-4.0."
    );
    s
}
