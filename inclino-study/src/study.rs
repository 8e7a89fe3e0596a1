//! The configurations, the runs and the parallel job queue.

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use crate::configs;
pub use crate::configs::{Precision, Variant};
use crate::data::Recording;
use crate::metrics::{angle_deg, Hist, RunStats, Stat};
use crate::peers::{Peer, PeerState};

/// The peers and their parameter sets (the crate defaults are Madgwick beta 0.1 and Mahony
/// kp 0.5, ki 0).
pub fn peers() -> Vec<Peer> {
    vec![
        Peer::Madgwick { beta: 0.01 },
        Peer::Madgwick { beta: 0.033 },
        Peer::Madgwick { beta: 0.1 },
        Peer::Madgwick { beta: 0.3 },
        Peer::Mahony { kp: 0.1, ki: 0.0 },
        Peer::Mahony { kp: 0.5, ki: 0.0 },
        Peer::Mahony { kp: 2.0, ki: 0.0 },
        Peer::Mahony { kp: 0.5, ki: 0.01 },
        Peer::AccelOnly,
        Peer::GyroOnly,
    ]
}

/// What a job runs. (A configuration is a few hundred bytes and a study a few thousand jobs:
/// boxing it would buy nothing.)
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Method {
    /// inclino in one precision and configuration.
    Inclino(Precision, Variant),
    /// A peer.
    Peer(Peer),
}

impl Method {
    /// `precision` column.
    pub fn precision(&self) -> &'static str {
        match self {
            Method::Inclino(p, _) => p.name(),
            Method::Peer(_) => "f64",
        }
    }
    /// `form` column.
    pub fn form(&self) -> &'static str {
        match self {
            Method::Inclino(_, v) => v.form_label(),
            Method::Peer(p) => p.name(),
        }
    }
    /// `options` column.
    pub fn options(&self) -> String {
        match self {
            Method::Inclino(_, v) => v.options(),
            Method::Peer(p) => p.options(),
        }
    }
}

/// One unit of work: a method on a recording.
#[derive(Clone, Copy, Debug)]
pub struct Job {
    /// Index into the recordings.
    pub rec: usize,
    /// What to run.
    pub method: Method,
    /// Keep a decimated error-over-time series for plotting.
    pub keep_series: bool,
}

/// A decimated error series: (time in s, largest error in the bucket in degrees).
pub type Series = Vec<(f64, f64)>;

/// The outcome of a job.
#[derive(Clone, Debug)]
pub struct JobResult {
    /// The job.
    pub job: Job,
    /// Statistics, or why the configuration was rejected.
    pub stats: Result<RunStats, String>,
    /// Error over time, if asked for.
    pub series: Option<Series>,
}

/// Largest number of points in a plotted series.
const SERIES_POINTS: usize = 1000;

struct SeriesBuilder {
    bucket: usize,
    count: usize,
    t0: f64,
    worst: f64,
    out: Series,
}

impl SeriesBuilder {
    fn new(rows: usize) -> SeriesBuilder {
        SeriesBuilder {
            bucket: rows.div_ceil(SERIES_POINTS).max(1),
            count: 0,
            t0: 0.0,
            worst: f64::NAN,
            out: Vec::new(),
        }
    }
    fn push(&mut self, t: f64, err: Option<f64>) {
        if self.count == 0 {
            self.t0 = t;
        }
        if let Some(e) = err {
            let e = if e.is_nan() { 180.0 } else { e };
            if self.worst.is_nan() || e > self.worst {
                self.worst = e;
            }
        }
        self.count += 1;
        if self.count == self.bucket {
            self.flush();
        }
    }
    fn flush(&mut self) {
        if self.count > 0 && !self.worst.is_nan() {
            self.out.push((self.t0, self.worst));
        }
        self.count = 0;
        self.worst = f64::NAN;
    }
    fn finish(mut self) -> Series {
        self.flush();
        self.out
    }
}

struct Scorer<'a> {
    rec: &'a Recording,
    stats: RunStats,
    series: Option<SeriesBuilder>,
}

impl<'a> Scorer<'a> {
    fn new(rec: &'a Recording, keep_series: bool) -> Scorer<'a> {
        Scorer {
            rec,
            stats: RunStats::default(),
            series: keep_series.then(|| SeriesBuilder::new(rec.rows.len())),
        }
    }
    fn score(&mut self, i: usize, est: [f64; 3]) {
        let row = &self.rec.rows[i];
        if !est.iter().all(|c| c.is_finite()) {
            self.stats.nonfinite += 1;
        }
        let err = row.up.map(|up| angle_deg(est, up));
        if let Some(e) = err {
            self.stats.all.push(e);
            if row.moving {
                self.stats.moving.push(e);
            }
        }
        if let Some(s) = &mut self.series {
            s.push(row.t, err);
        }
    }
    fn finish(self) -> (RunStats, Option<Series>) {
        (self.stats, self.series.map(SeriesBuilder::finish))
    }
}

/// Runs inclino in a precision over a recording and scores it: the error against the truth
/// and, unless the precision is f64, the deviation from the f64 run of the same configuration.
pub fn run_inclino(
    rec: &Recording,
    precision: Precision,
    variant: &Variant,
    keep_series: bool,
) -> Result<(RunStats, Option<Series>), String> {
    let compare_with_f64 = precision != Precision::F64;
    let mut scorer = Scorer::new(rec, keep_series);
    let mut dev = Stat::default();
    let mut hist = Hist::default();
    let (mut big, mut big_horizontal, mut big_saturated) = (0u64, 0u64, 0u64);
    let window = (1.0 / rec.dt).round() as usize;
    let mut last_saturation: Option<usize> = None;
    let (mut fallback, mut acc_rej, mut gyr_rej) = (0u64, 0u64, 0u64);
    configs::run(rec, precision, variant, compare_with_f64, |i, step| {
        fallback += u64::from(step.fallback);
        acc_rej += u64::from(step.accel_rejected);
        gyr_rej += u64::from(step.gyro_rejected);
        scorer.score(i, step.rest);
        if let Some(r64) = step.reference {
            let d = angle_deg(step.rest, r64);
            dev.push(d);
            hist.push(d);
            if rec.rows[i].gyr.iter().any(|g| g.abs() > 8.0) {
                last_saturation = Some(i);
            }
            if d > 1.0 {
                big += 1;
                if r64[2].abs() < 0.1 {
                    big_horizontal += 1;
                }
                if last_saturation.is_some_and(|k| i - k <= window) {
                    big_saturated += 1;
                }
            }
        }
    })?;
    let (mut stats, series) = scorer.finish();
    stats.fallback_steps = Some(fallback);
    stats.accel_rejected = Some(acc_rej);
    stats.gyro_rejected = Some(gyr_rej);
    stats.dev = compare_with_f64.then_some(dev);
    stats.dev_hist = compare_with_f64.then_some(hist);
    stats.dev_over_1deg = big;
    stats.dev_over_1deg_near_horizontal = big_horizontal;
    stats.dev_over_1deg_after_saturation = big_saturated;
    Ok((stats, series))
}

/// Runs a peer over a recording. Row 0 initialises (its estimate is the first accelerometer
/// direction, as for inclino); each later row is one filter step.
pub fn run_peer(rec: &Recording, peer: Peer, keep_series: bool) -> (RunStats, Option<Series>) {
    let mut scorer = Scorer::new(rec, keep_series);
    let Some(first) = rec.rows.first() else {
        return scorer.finish();
    };
    let mut state = PeerState::new(peer, first.acc, rec.dt);
    scorer.score(0, state.up());
    for (i, row) in rec.rows.iter().enumerate().skip(1) {
        let up = state.step(row.acc, row.gyr);
        scorer.score(i, up);
    }
    scorer.finish()
}

/// Runs one job.
pub fn run_job(recs: &[Recording], job: Job) -> JobResult {
    let rec = &recs[job.rec];
    let (stats, series) = match job.method {
        Method::Inclino(p, v) => match run_inclino(rec, p, &v, job.keep_series) {
            Ok((s, series)) => (Ok(s), series),
            Err(e) => (Err(e), None),
        },
        Method::Peer(peer) => {
            let (s, series) = run_peer(rec, peer, job.keep_series);
            (Ok(s), series)
        }
    };
    JobResult { job, stats, series }
}

/// The jobs of a study: the grid in every precision, the wGyro sweep in every precision,
/// and the peers, on every recording.
pub fn jobs(n_recordings: usize, precisions: &[Precision]) -> Vec<Job> {
    let mut v = Vec::new();
    let grid = configs::grid();
    for rec in 0..n_recordings {
        for &p in precisions {
            for g in &grid {
                v.push(Job {
                    rec,
                    method: Method::Inclino(p, *g),
                    keep_series: *g == Variant::article() || *g == Variant::rotation_tuned(),
                });
            }
            let sweeps = configs::w_sweep()
                .into_iter()
                .chain(configs::tau_sweep())
                .map(|(_, v)| v);
            for s in sweeps {
                if !grid.contains(&s) {
                    v.push(Job {
                        rec,
                        method: Method::Inclino(p, s),
                        keep_series: false,
                    });
                }
            }
        }
        for peer in peers() {
            v.push(Job {
                rec,
                method: Method::Peer(peer),
                keep_series: matches!(
                    peer,
                    Peer::Madgwick { beta: 0.1 }
                        | Peer::Mahony { kp: 0.5, ki: 0.0 }
                        | Peer::AccelOnly
                        | Peer::GyroOnly
                ),
            });
        }
    }
    v
}

/// Runs all jobs on `threads` worker threads (rayon), with a progress bar on stderr when it is
/// a terminal. Results come back in job order.
pub fn run_all(recs: &[Recording], jobs: &[Job], threads: usize) -> anyhow::Result<Vec<JobResult>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()?;
    let rows = |j: &Job| recs[j.rec].rows.len() as u64;
    let bar = ProgressBar::new(jobs.iter().map(rows).sum());
    bar.set_style(ProgressStyle::with_template(
        "{bar:40} {percent:>3}% of the samples, {elapsed} elapsed, ~{eta} left",
    )?);
    let results = pool.install(|| {
        jobs.par_iter()
            .map(|&j| {
                let r = run_job(recs, j);
                bar.inc(rows(&j));
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    Ok(results)
}
