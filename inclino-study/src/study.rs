//! The configurations, the runs and the parallel job queue.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use inclino::{Config, Estimator, Form, GyroBias, Mode, Scalar, TimeStep};

use crate::data::Recording;
use crate::metrics::{angle_deg, Hist, RunStats, Stat};
use crate::peers::{Peer, PeerState};

/// The numeric types studied.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Precision {
    /// IEEE double: the reference.
    F64,
    /// IEEE single.
    F32,
    /// Q16.16 (`fixed::types::I16F16`), range ±32768.
    I16F16,
    /// Q4.28 (`fixed::types::I4F28`), range ±8.
    I4F28,
    /// Q4.12 (`fixed::types::I4F12`), range ±8, 16 bits.
    I4F12,
    /// Q8.24 (`fixed::types::I8F24`), range ±128: not one of the shipped formats of the
    /// issue, measured beside them because BROAD's gyro rates exceed ±8 rad/s.
    I8F24,
    /// Q6.10 (`fixed::types::I6F10`), range ±32, 16 bits: likewise.
    I6F10,
}

impl Precision {
    /// All, in table order.
    pub const ALL: [Precision; 7] = [
        Precision::F64,
        Precision::F32,
        Precision::I16F16,
        Precision::I4F28,
        Precision::I4F12,
        Precision::I8F24,
        Precision::I6F10,
    ];
    /// Name as in the `precision` column (and in target/cost/cost.csv).
    pub fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
            Precision::I16F16 => "I16F16",
            Precision::I4F28 => "I4F28",
            Precision::I4F12 => "I4F12",
            Precision::I8F24 => "I8F24",
            Precision::I6F10 => "I6F10",
        }
    }
    /// Parses a name (case-insensitive).
    pub fn parse(s: &str) -> Option<Precision> {
        Precision::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
    }
}

/// Name of a form as in the `form` column.
pub fn form_name(form: Form) -> &'static str {
    match form {
        Form::SinTan => "SinTan",
        Form::CotSec => "CotSec",
    }
}

/// One estimator configuration: an `inclino::Config` (its axis map is always the library's
/// default, RateAxz = −gyr_y, RateAyz = +gyr_x).
///
/// A configuration is one line in [`grid`]; a new library option needs only its line there
/// and, so that tables tell it apart, its key in [`Variant::options`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variant {
    /// The library configuration.
    pub config: Config,
}

impl Variant {
    /// The article's configuration (`Config::default()`): form A, wGyro 10, no trapezoid,
    /// threshold 0.01.
    pub fn article() -> Variant {
        Variant {
            config: Config::default(),
        }
    }
    /// The rotation mode as the library tunes it (`Config::rotation()`).
    pub fn rotation_tuned() -> Variant {
        Variant {
            config: Config::rotation(),
        }
    }
    /// The library configuration.
    pub fn config(&self) -> Config {
        self.config
    }
    /// Whether this is the article's method.
    pub fn is_article_mode(&self) -> bool {
        self.config.mode == Mode::Article
    }
    /// The `form` column: SinTan / CotSec in article mode, Rotation in rotation mode.
    pub fn form_label(&self) -> &'static str {
        match self.config.mode {
            Mode::Article => form_name(self.config.form),
            Mode::Rotation => "Rotation",
        }
    }
    /// The `options` column: everything but precision and form, no commas. For the article
    /// mode without the later options it is `w=10 trap=off rz=0.01`.
    pub fn options(&self) -> String {
        let c = &self.config;
        let mut v = Vec::new();
        match c.time_constant_s {
            Some(t) => v.push(format!("tau={t}s")),
            None => v.push(format!("w={}", c.w_gyro)),
        }
        v.push(format!("trap={}", if c.trapezoid { "on" } else { "off" }));
        if c.mode == Mode::Article {
            v.push(format!("rz={}", c.rz_threshold));
        }
        if let Some(b) = c.gyro_bias {
            if b == GyroBias::default() {
                v.push("bias=on".into());
            } else {
                v.push(format!(
                    "bias=startup{}s/online{}",
                    b.startup_s,
                    b.online_tau_s.map_or("-".into(), |t| format!("{t}s"))
                ));
            }
        }
        if let Some(g) = c.accel_gate_g {
            v.push(format!("gate={g}g"));
        }
        if let Some(l) = c.accel_lpf_s {
            v.push(format!("lpf={l}s"));
        }
        if *c == Config::rotation() {
            v.push("(Config::rotation())".into());
        }
        v.join(" ")
    }
    /// The same options in the other form.
    pub fn with_form(self, form: Form) -> Variant {
        let mut v = self;
        v.config.form = form;
        v
    }
    /// The same options with another weight wGyro (and no time constant).
    pub fn with_w(self, w_gyro: f64) -> Variant {
        let mut v = self;
        v.config.w_gyro = w_gyro;
        v.config.time_constant_s = None;
        v
    }
    /// The same options with the weight given as a time constant, s.
    pub fn with_tau(self, tau_s: f64) -> Variant {
        let mut v = self;
        v.config.time_constant_s = Some(tau_s);
        v
    }
    /// Changes the configuration by `f`.
    pub fn with(self, f: impl FnOnce(&mut Config)) -> Variant {
        let mut v = self;
        f(&mut v.config);
        v
    }
}

/// The weights of the wGyro sweep (article mode, form A, no trapezoid, threshold 0.01).
pub const W_SWEEP: [f64; 19] = [
    1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0, 70.0, 100.0, 150.0, 200.0, 300.0, 500.0,
    1000.0, 2000.0, 5000.0,
];

/// The time constants (s) of the rotation-mode sweep (rotation mode, nothing else on).
pub const TAU_SWEEP: [f64; 9] = [0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0];

/// The plain rotation mode: the article's weight (wGyro 10), nothing else on.
pub fn rotation_plain() -> Variant {
    Variant::article().with(|c| c.mode = Mode::Rotation)
}

/// The main grid, run in every precision, one line per configuration: the article's method
/// in both forms × trapezoid × fallback threshold at wGyro 10, the later options on the
/// article's method, and the rotation mode from plain to `Config::rotation()`.
pub fn grid() -> Vec<Variant> {
    let a = Variant::article();
    let b = a.with_form(Form::CotSec);
    let r = rotation_plain();
    let tuned = Variant::rotation_tuned();
    vec![
        a,
        a.with(|c| c.trapezoid = true),
        a.with(|c| c.rz_threshold = 0.1),
        a.with(|c| (c.trapezoid, c.rz_threshold) = (true, 0.1)),
        b,
        b.with(|c| c.trapezoid = true),
        b.with(|c| c.rz_threshold = 0.1),
        b.with(|c| (c.trapezoid, c.rz_threshold) = (true, 0.1)),
        a.with(|c| c.gyro_bias = Some(GyroBias::default())),
        a.with(|c| c.accel_gate_g = Some(0.1)),
        a.with_tau(1.0),
        r,
        r.with(|c| c.trapezoid = true),
        r.with_tau(1.0),
        r.with_tau(1.0)
            .with(|c| c.gyro_bias = Some(GyroBias::default())),
        r.with_tau(1.0).with(|c| c.accel_lpf_s = Some(1.5)),
        r.with_tau(1.0).with(|c| c.accel_gate_g = Some(0.1)),
        tuned.with(|c| c.gyro_bias = None),
        tuned.with(|c| c.accel_lpf_s = None),
        tuned,
    ]
}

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

/// What a job runs.
#[derive(Clone, Copy, Debug, PartialEq)]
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

fn to3<T: Scalar>(v: [f64; 3]) -> [T; 3] {
    v.map(T::from_f64)
}

fn from3<T: Scalar>(v: [T; 3]) -> [f64; 3] {
    v.map(T::to_f64)
}

/// Runs inclino in precision `T` over a recording, alongside the f64 run of the same
/// configuration (for the deviation), unless `T` is f64.
fn run_typed<T: Scalar>(
    rec: &Recording,
    variant: &Variant,
    compare_with_f64: bool,
    keep_series: bool,
) -> Result<(RunStats, Option<Series>), String> {
    let config = variant.config();
    let mut est = Estimator::<T>::new(&config).map_err(|e| format!("config rejected: {e}"))?;
    let dt = TimeStep::<T>::from_seconds(rec.dt).map_err(|e| format!("time step rejected: {e}"))?;
    let mut reference = if compare_with_f64 {
        let r = Estimator::<f64>::new(&config).map_err(|e| format!("f64 config rejected: {e}"))?;
        let dt64 =
            TimeStep::<f64>::from_seconds(rec.dt).map_err(|e| format!("f64 time step: {e}"))?;
        Some((r, dt64))
    } else {
        None
    };
    // Raw counts, when the recording has them, go through the library's conversion in `T`.
    let raw_acc = match rec.raw.as_ref().and_then(|r| r.acc.as_ref()) {
        Some((c, per, bits)) => Some((c, crate::units::channel::<T>(*bits, *per, false)?)),
        None => None,
    };
    let raw_gyr = match rec.raw.as_ref().and_then(|r| r.gyr.as_ref()) {
        Some((c, per, bits)) => Some((c, crate::units::channel::<T>(*bits, *per, true)?)),
        None => None,
    };
    let remap = rec.raw.as_ref().map(|r| r.remap);
    let convert = |counts: &[i32; 3], conv: &inclino::units::Converter<T>| -> [T; 3] {
        let v = counts.map(|c| conv.convert_clamped(c));
        match remap {
            Some(m) => [0, 1, 2].map(|i| {
                let x = v[m.index[i]];
                if m.sign[i] < 0.0 {
                    x.neg_s()
                } else {
                    x
                }
            }),
            None => v,
        }
    };
    let mut scorer = Scorer::new(rec, keep_series);
    let mut dev = Stat::default();
    let mut hist = Hist::default();
    let (mut big, mut big_horizontal, mut big_saturated) = (0u64, 0u64, 0u64);
    let window = (1.0 / rec.dt).round() as usize;
    let mut last_saturation: Option<usize> = None;
    let (mut fallback, mut acc_rej, mut gyr_rej) = (0u64, 0u64, 0u64);
    for (i, row) in rec.rows.iter().enumerate() {
        let acc = match &raw_acc {
            Some((c, conv)) => convert(&c[i], conv),
            None => to3::<T>(row.acc),
        };
        let gyr = match &raw_gyr {
            Some((c, conv)) => convert(&c[i], conv),
            None => to3::<T>(row.gyr),
        };
        let out = est.update(acc, gyr, &dt);
        fallback += u64::from(out.fallback);
        acc_rej += u64::from(out.accel_rejected);
        gyr_rej += u64::from(out.gyro_rejected);
        let rest = from3(out.rest);
        scorer.score(i, rest);
        if let Some((r, dt64)) = &mut reference {
            let o64 = r.update(row.acc, row.gyr, dt64);
            let d = angle_deg(rest, o64.rest);
            dev.push(d);
            hist.push(d);
            if row.gyr.iter().any(|g| g.abs() > 8.0) {
                last_saturation = Some(i);
            }
            if d > 1.0 {
                big += 1;
                if o64.rest[2].abs() < 0.1 {
                    big_horizontal += 1;
                }
                if last_saturation.is_some_and(|k| i - k <= window) {
                    big_saturated += 1;
                }
            }
        }
    }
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

/// Runs inclino in a precision over a recording.
pub fn run_inclino(
    rec: &Recording,
    precision: Precision,
    variant: &Variant,
    keep_series: bool,
) -> Result<(RunStats, Option<Series>), String> {
    match precision {
        Precision::F64 => run_typed::<f64>(rec, variant, false, keep_series),
        Precision::F32 => run_typed::<f32>(rec, variant, true, keep_series),
        Precision::I16F16 => run_typed::<I16F16>(rec, variant, true, keep_series),
        Precision::I4F28 => run_typed::<I4F28>(rec, variant, true, keep_series),
        Precision::I4F12 => run_typed::<I4F12>(rec, variant, true, keep_series),
        Precision::I8F24 => run_typed::<I8F24>(rec, variant, true, keep_series),
        Precision::I6F10 => run_typed::<I6F10>(rec, variant, true, keep_series),
    }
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
    let grid = grid();
    for rec in 0..n_recordings {
        for &p in precisions {
            for g in &grid {
                v.push(Job {
                    rec,
                    method: Method::Inclino(p, *g),
                    keep_series: *g == Variant::article() || *g == Variant::rotation_tuned(),
                });
            }
            let sweeps = W_SWEEP
                .iter()
                .map(|&w| Variant::article().with_w(w))
                .chain(TAU_SWEEP.iter().map(|&t| rotation_plain().with_tau(t)));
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

/// Runs all jobs on `threads` worker threads, reporting progress on stderr when the run
/// takes longer than a moment. Results come back in job order.
pub fn run_all(recs: &[Recording], jobs: &[Job], threads: usize) -> Vec<JobResult> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<JobResult>>> = Mutex::new(vec![None; jobs.len()]);
    let start = Instant::now();
    let last_report = Mutex::new(Instant::now());
    let tty = std::io::stderr().is_terminal();
    let total_rows: usize = jobs.iter().map(|j| recs[j.rec].rows.len()).sum();
    let rows_done = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= jobs.len() {
                    break;
                }
                let r = run_job(recs, jobs[k]);
                if let Ok(mut g) = results.lock() {
                    g[k] = Some(r);
                }
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                let rd =
                    rows_done.fetch_add(recs[jobs[k].rec].rows.len(), Ordering::Relaxed)
                        + recs[jobs[k].rec].rows.len();
                if let Ok(mut last) = last_report.lock() {
                    let every = if tty {
                        Duration::from_millis(200)
                    } else {
                        Duration::from_secs(5)
                    };
                    if (last.elapsed() >= every && start.elapsed() >= Duration::from_secs(1))
                        || (d == jobs.len() && start.elapsed() >= Duration::from_secs(1))
                    {
                        *last = Instant::now();
                        let frac = rd as f64 / total_rows.max(1) as f64;
                        let el = start.elapsed().as_secs_f64();
                        let eta = if frac > 0.0 { el / frac - el } else { 0.0 };
                        let j = &jobs[k];
                        let msg = format!(
                            "progress: {d}/{} runs ({:.0}% of samples), {el:.0} s elapsed, ~{eta:.0} s left; last: {} {} {} {}",
                            jobs.len(),
                            100.0 * frac,
                            recs[j.rec].name,
                            j.method.precision(),
                            j.method.form(),
                            j.method.options()
                        );
                        let mut e = std::io::stderr().lock();
                        if tty {
                            let _ = write!(e, "\r\x1b[K{msg}");
                            if d == jobs.len() {
                                let _ = writeln!(e);
                            }
                        } else {
                            let _ = writeln!(e, "{msg}");
                        }
                    }
                }
            });
        }
    });
    let v = results.into_inner().unwrap_or_default();
    v.into_iter().flatten().collect()
}
