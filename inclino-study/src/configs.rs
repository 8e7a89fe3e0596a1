//! The configurations the study runs, how each is labelled, and how one is run over a
//! recording in a given precision. This is the only module that constructs or steps
//! `inclino::Estimator`: everything else holds a [`Variant`] as data and asks this module to
//! run it, label it or time it.

use std::hint::black_box;
use std::time::Instant;

use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use inclino::presets::Preset;
use inclino::{
    AxisMap, BiasConfig, Config, DynEstimator, Form, GyroBias, LowPass, ModeConfig, Scalar,
    TimeStep, Weight,
};

use crate::data::Recording;

/// The numeric types studied, in the order of their resolution: the floats, then the 32-bit
/// and the 16-bit Q formats, each by fractional bits (most first).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum)]
pub enum Precision {
    /// IEEE double: the reference.
    #[value(name = "f64")]
    F64,
    /// IEEE single.
    #[value(name = "f32")]
    F32,
    /// Q4.28 (`fixed::types::I4F28`), range ±8.
    #[value(name = "I4F28")]
    I4F28,
    /// Q8.24 (`fixed::types::I8F24`), range ±128: measured beside the shipped formats because
    /// BROAD's gyro rates exceed ±8 rad/s.
    #[value(name = "I8F24")]
    I8F24,
    /// Q16.16 (`fixed::types::I16F16`), range ±32768.
    #[value(name = "I16F16")]
    I16F16,
    /// Q4.12 (`fixed::types::I4F12`), range ±8, 16 bits.
    #[value(name = "I4F12")]
    I4F12,
    /// Q6.10 (`fixed::types::I6F10`), range ±32, 16 bits: likewise beside the shipped ones.
    #[value(name = "I6F10")]
    I6F10,
}

impl Precision {
    /// All, by resolution (the order of every table and plot).
    pub const ALL: [Precision; 7] = [
        Precision::F64,
        Precision::F32,
        Precision::I4F28,
        Precision::I8F24,
        Precision::I16F16,
        Precision::I4F12,
        Precision::I6F10,
    ];
    /// Name as in the `precision` column (and in the cost table).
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
    /// Storage width in bits.
    pub fn bits(self) -> u32 {
        match self {
            Precision::F64 => 64,
            Precision::F32 | Precision::I16F16 | Precision::I4F28 | Precision::I8F24 => 32,
            Precision::I4F12 | Precision::I6F10 => 16,
        }
    }
}

/// Parses a precision's name (case-insensitive).
pub fn parse_precision(s: &str) -> Option<Precision> {
    Precision::ALL
        .into_iter()
        .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
}

/// One estimator configuration (its axis map is always the library's default, RateAxz =
/// −gyr_y, RateAyz = +gyr_x). Results carry it as data; its labels are derived from it, never
/// the other way round.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variant {
    config: Config,
}

impl Variant {
    /// The article's configuration (`Config::default()`): form A, wGyro 10, no trapezoid,
    /// threshold 0.01.
    pub fn article() -> Variant {
        Variant {
            config: Config::default(),
        }
    }
    /// The article's configuration in form B (CotSec).
    pub fn article_cotsec() -> Variant {
        Variant::article().with(|c| set_article(c, Some(Form::CotSec), None))
    }
    /// The plain rotation mode: the article's weight (wGyro 10), nothing else on.
    pub fn rotation_plain() -> Variant {
        Variant::article().with(|c| c.mode = ModeConfig::Rotation)
    }
    /// The rotation mode as the library tunes it (`Config::rotation()`).
    pub fn rotation_tuned() -> Variant {
        Variant {
            config: Config::rotation(),
        }
    }
    /// The recommended preset (`Config::RECOMMENDED`).
    pub fn recommended() -> Variant {
        Variant {
            config: Config::RECOMMENDED,
        }
    }
    /// Whether this is the article's method.
    pub fn is_article_mode(&self) -> bool {
        matches!(self.config.mode, ModeConfig::Article { .. })
    }
    /// The `form` column: SinTan / CotSec in article mode, Rotation in rotation mode.
    pub fn form_label(&self) -> &'static str {
        match self.config.mode {
            ModeConfig::Article {
                form: Form::SinTan, ..
            } => "SinTan",
            ModeConfig::Article {
                form: Form::CotSec, ..
            } => "CotSec",
            ModeConfig::Rotation => "Rotation",
        }
    }
    /// The `options` column: everything but precision and form, no commas. For the article
    /// mode without the later options it is `w=10 trap=off rz=0.01`.
    pub fn options(&self) -> String {
        let c = &self.config;
        let mut v = Vec::new();
        match c.weight {
            Weight::TimeConstant(t) => v.push(format!("tau={t}s")),
            Weight::WGyro(w) => v.push(format!("w={w}")),
        }
        v.push(format!("trap={}", if c.trapezoid { "on" } else { "off" }));
        if let ModeConfig::Article { rz_threshold, .. } = c.mode {
            v.push(format!("rz={rz_threshold}"));
        }
        if let Some(BiasConfig::AtRest(b)) = c.gyro_bias {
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
        match c.accel_lpf {
            Some(LowPass::FirstOrder(l)) => v.push(format!("lpf={l}s")),
            Some(LowPass::SecondOrder(l)) => v.push(format!("lpf2={l}s")),
            None => {}
        }
        if let Some(BiasConfig::Tracking(_)) = c.gyro_bias {
            v.push("tracker=on".into());
        }
        if c.rejection.is_some() {
            v.push("reject=on".into());
        }
        if c.sensor_range.is_some() {
            v.push("range=on".into());
        }
        if *c == Config::rotation() {
            v.push("(Config::rotation())".into());
        }
        if *c == Config::RECOMMENDED {
            v.push("(recommended)".into());
        }
        v.join(" ")
    }
    /// The name of a headline configuration, for prose and plots.
    pub fn headline_name(&self) -> Option<&'static str> {
        headline()
            .into_iter()
            .find(|(_, v)| v == self)
            .map(|(n, _)| n)
    }
    /// The same options with another weight wGyro (and no time constant).
    pub fn with_w(self, w_gyro: f64) -> Variant {
        self.with(|c| c.weight = Weight::WGyro(w_gyro))
    }
    /// The same options with the weight given as a time constant, s.
    pub fn with_tau(self, tau_s: f64) -> Variant {
        self.with(|c| c.weight = Weight::TimeConstant(tau_s))
    }
    fn with(self, f: impl FnOnce(&mut Config)) -> Variant {
        let mut v = self;
        f(&mut v.config);
        v
    }
}

/// Sets the article mode's form and threshold (the article mode with its defaults first,
/// if the configuration was in another mode).
fn set_article(c: &mut Config, form: Option<Form>, rz: Option<f64>) {
    let (f0, r0) = match c.mode {
        ModeConfig::Article {
            form, rz_threshold, ..
        } => (form, rz_threshold),
        ModeConfig::Rotation => (Form::SinTan, 0.01),
    };
    c.mode = ModeConfig::Article {
        form: form.unwrap_or(f0),
        rz_threshold: rz.unwrap_or(r0),
        axis_map: AxisMap::RIGHT_HANDED,
    };
}

/// The weights of the wGyro sweep (article mode, form A, no trapezoid, threshold 0.01).
pub const W_SWEEP: [f64; 19] = [
    1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0, 70.0, 100.0, 150.0, 200.0, 300.0, 500.0,
    1000.0, 2000.0, 5000.0,
];

/// The time constants (s) of the rotation-mode sweep (rotation mode, nothing else on).
pub const TAU_SWEEP: [f64; 9] = [0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0];

/// The wGyro sweep: (wGyro, configuration).
pub fn w_sweep() -> [(f64, Variant); 19] {
    W_SWEEP.map(|w| (w, Variant::article().with_w(w)))
}

/// The τ sweep of the plain rotation mode: (τ in s, configuration).
pub fn tau_sweep() -> [(f64, Variant); 9] {
    TAU_SWEEP.map(|t| (t, Variant::rotation_plain().with_tau(t)))
}

/// The headline configurations with their names: the library's presets
/// (`inclino::presets::Preset::ALL`: the article's method in both forms, the plain rotation
/// mode, the tuned one and the recommended one), under the names the cost harness uses.
pub fn headline() -> [(&'static str, Variant); 5] {
    Preset::ALL.map(|p| (p.name(), Variant { config: p.config() }))
}

/// The configurations the MCU cycle harness times, under the `mode` names of its cost table
/// (the presets, as [`headline`]).
pub fn harness_modes() -> [(&'static str, Variant); 5] {
    headline()
}

/// The main grid, run in every precision, one line per configuration: the article's method
/// in both forms × trapezoid × fallback threshold at wGyro 10, the later options on the
/// article's method, and the rotation mode from plain to `Config::rotation()`.
pub fn grid() -> Vec<Variant> {
    let a = Variant::article();
    let b = Variant::article_cotsec();
    let r = Variant::rotation_plain();
    let tuned = Variant::rotation_tuned();
    let r1 = r.with_tau(1.0);
    vec![
        a,
        a.with(|c| c.trapezoid = true),
        a.with(|c| set_article(c, None, Some(0.1))),
        a.with(|c| {
            c.trapezoid = true;
            set_article(c, None, Some(0.1))
        }),
        b,
        b.with(|c| c.trapezoid = true),
        b.with(|c| set_article(c, None, Some(0.1))),
        b.with(|c| {
            c.trapezoid = true;
            set_article(c, None, Some(0.1))
        }),
        a.with(|c| c.gyro_bias = Some(GyroBias::default().into())),
        a.with(|c| c.accel_gate_g = Some(0.1)),
        a.with_tau(1.0),
        r,
        r.with(|c| c.trapezoid = true),
        r1,
        r1.with(|c| c.gyro_bias = Some(GyroBias::default().into())),
        r1.with(|c| c.accel_lpf = Some(LowPass::FirstOrder(1.5))),
        r1.with(|c| c.accel_gate_g = Some(0.1)),
        tuned.with(|c| c.gyro_bias = None),
        tuned.with(|c| c.accel_lpf = None),
        tuned,
        Variant::recommended(),
    ]
}

/// What one estimator step produced, in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// The estimated up direction (`Output::rest`).
    pub rest: [f64; 3],
    /// The f64 run's estimate of the same configuration on the same row, when asked for.
    pub reference: Option<[f64; 3]>,
    /// The step took the Rz ≈ 0 fallback.
    pub fallback: bool,
    /// The step rejected the accelerometer sample.
    pub accel_rejected: bool,
    /// The step rejected the gyroscope sample.
    pub gyro_rejected: bool,
}

/// One row's (accelerometer in g, gyro in rad/s) in `T`.
type Sample<T> = ([T; 3], [T; 3]);

/// Raw counts with their converter to `T`.
type CountsIn<'a, T> = (&'a Vec<[i32; 3]>, inclino::units::Converter<T>);

/// The inputs of every row in `T`: raw counts, when the recording has them, go through the
/// library's conversion in `T` (as firmware would), the rest from the f64 values.
fn inputs<T: Scalar>(rec: &Recording) -> Result<Vec<Sample<T>>, String> {
    type Counts = (Vec<[i32; 3]>, f64, u8);
    fn conv<T: Scalar>(
        raw: Option<&Counts>,
        gyro: bool,
    ) -> Result<Option<CountsIn<'_, T>>, String> {
        raw.map(|(c, per, bits)| crate::units::channel::<T>(*bits, *per, gyro).map(|k| (c, k)))
            .transpose()
    }
    let raw_acc = conv::<T>(rec.raw.as_ref().and_then(|r| r.acc.as_ref()), false)?;
    let raw_gyr = conv::<T>(rec.raw.as_ref().and_then(|r| r.gyr.as_ref()), true)?;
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
    Ok(rec
        .rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let acc = match &raw_acc {
                Some((c, k)) => convert(&c[i], k),
                None => row.acc.map(T::from_f64),
            };
            let gyr = match &raw_gyr {
                Some((c, k)) => convert(&c[i], k),
                None => row.gyr.map(T::from_f64),
            };
            (acc, gyr)
        })
        .collect())
}

fn estimator<T: Scalar>(
    variant: &Variant,
    dt: f64,
) -> Result<(DynEstimator<T>, TimeStep<T>), String> {
    let est = variant
        .config
        .build::<T>()
        .map_err(|e| format!("config rejected: {e}"))?;
    let dt = TimeStep::<T>::from_seconds(dt).map_err(|e| format!("time step rejected: {e}"))?;
    Ok((est, dt))
}

/// A computation generic over the scalar type, run in the type a [`Precision`] names.
trait InType {
    type Out;
    fn call<T: Scalar>(self) -> Self::Out;
}

fn in_type<F: InType>(precision: Precision, f: F) -> F::Out {
    match precision {
        Precision::F64 => f.call::<f64>(),
        Precision::F32 => f.call::<f32>(),
        Precision::I16F16 => f.call::<I16F16>(),
        Precision::I4F28 => f.call::<I4F28>(),
        Precision::I4F12 => f.call::<I4F12>(),
        Precision::I8F24 => f.call::<I8F24>(),
        Precision::I6F10 => f.call::<I6F10>(),
    }
}

struct Run<'a> {
    rec: &'a Recording,
    variant: &'a Variant,
    with_reference: bool,
    each: &'a mut dyn FnMut(usize, &Step),
}

impl InType for Run<'_> {
    type Out = Result<(), String>;
    fn call<T: Scalar>(self) -> Self::Out {
        let (rec, variant) = (self.rec, self.variant);
        let (mut est, dt) = estimator::<T>(variant, rec.dt)?;
        let mut reference = if self.with_reference {
            Some(estimator::<f64>(variant, rec.dt)?)
        } else {
            None
        };
        for (i, ((acc, gyr), row)) in inputs::<T>(rec)?.into_iter().zip(&rec.rows).enumerate() {
            let out = est.update(acc, gyr, dt);
            let step = Step {
                rest: out.rest.map(T::to_f64),
                reference: reference
                    .as_mut()
                    .map(|(r, dt64)| r.update(row.acc, row.gyr, *dt64).rest),
                fallback: out.fallback(),
                accel_rejected: out.accel_rejected(),
                gyro_rejected: out.gyro_rejected(),
            };
            (self.each)(i, &step);
        }
        Ok(())
    }
}

/// Runs `variant` in `precision` over a recording, calling `each` with every row's index and
/// step; with `with_reference`, also the f64 run of the same configuration on the same rows
/// (from the rows' f64 values). An error says why the configuration or time step was rejected.
pub fn run(
    rec: &Recording,
    precision: Precision,
    variant: &Variant,
    with_reference: bool,
    mut each: impl FnMut(usize, &Step),
) -> Result<(), String> {
    in_type(
        precision,
        Run {
            rec,
            variant,
            with_reference,
            each: &mut each,
        },
    )
}

struct Time<'a> {
    rec: &'a Recording,
    variant: &'a Variant,
    repeats: usize,
}

impl InType for Time<'_> {
    type Out = Result<f64, String>;
    fn call<T: Scalar>(self) -> Self::Out {
        let inputs = inputs::<T>(self.rec)?;
        let mut best = f64::INFINITY;
        for _ in 0..self.repeats.max(1) {
            let (mut est, dt) = estimator::<T>(self.variant, self.rec.dt)?;
            let start = Instant::now();
            for (acc, gyr) in &inputs {
                black_box(est.update(black_box(*acc), black_box(*gyr), dt));
            }
            let ns = start.elapsed().as_secs_f64() * 1e9 / inputs.len().max(1) as f64;
            best = best.min(ns);
        }
        Ok(best)
    }
}

/// Host time of one `update` in ns: the fastest of `repeats` passes over the recording's rows,
/// inputs converted beforehand, the estimator built outside the timed loop.
pub fn host_ns_per_step(
    rec: &Recording,
    precision: Precision,
    variant: &Variant,
    repeats: usize,
) -> Result<f64, String> {
    in_type(
        precision,
        Time {
            rec,
            variant,
            repeats,
        },
    )
}
