//! Soak test: drives every numeric type through random configurations and hostile input,
//! checks every output, and measures the recovery on clean still data after each sequence.
//!
//! ```text
//! cargo run --release --example soak -- [--steps N] [--seed S] [--markdown]
//! ```
//!
//! `--steps` is the number of hostile steps per numeric type (default 10,000,000; `.ci/run`
//! runs a short version). Each sequence: a random valid configuration (mode, weight,
//! stages), a time step (constant, or from a timer with jitter), then 2,000 steps of one
//! input class: arbitrary bit patterns, physical noise (±16 g, ±35 rad/s), a fast spin
//! (30 rad/s), garbage alternating with good samples, or a saturated burst; then clean still
//! input (a random "up", gyro zero) until the estimate is within 1° of it.
//!
//! The recovery time is reported against the aim `3τ + 1 s` over every configuration, and
//! over those with a bias stage that corrects the tilt at rest (both bias stages do by
//! default): without one the estimator is a first-order filter, which needs 4.2 τ from 60°
//! to 1°. `SOAK_DEBUG=1` prints each sequence that misses the aim.
//!
//! Checked on every output: `Rest` finite and of unit length within 4 LSB (fixed point) or
//! 4·ε·4 (floats: `f32` 1.9e-6, `f64` 3.6e-15, relative); the flags consistent with the
//! input (`accel_rejected` exactly when the sample is zero or not finite, `gyro_rejected`
//! exactly when a rate is not finite, `initialized` never falls). The process exits with
//! status 1 on the first violation, printing it.

use fixed::types::*;
use inclino::scalar::Format;
use inclino::{
    BiasConfig, Config, GyroBias, LowPass, ModeConfig, Scalar, TickClock, TimeStep, Weight,
};
use std::process::ExitCode;

/// A small deterministic generator (splitmix64).
struct Rng(u64);
impl Rng {
    fn u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn f(&mut self) -> f64 {
        (self.u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f()
    }
    fn pick(&mut self, n: u64) -> u64 {
        self.u64() % n
    }
    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 0.1 && n <= 1.0 {
                return v.map(|c| c / n);
            }
        }
    }
}

fn random_config(r: &mut Rng) -> Config {
    let mode = if r.pick(2) == 0 {
        ModeConfig::Article {
            form: if r.pick(2) == 0 {
                inclino::Form::SinTan
            } else {
                inclino::Form::CotSec
            },
            rz_threshold: r.range(0.0, 0.2),
            axis_map: inclino::AxisMap::RIGHT_HANDED,
        }
    } else {
        ModeConfig::Rotation
    };
    Config {
        mode,
        weight: if r.pick(2) == 0 {
            Weight::WGyro(r.range(1.0, 200.0))
        } else {
            Weight::TimeConstant(r.range(0.05, 2.0))
        },
        trapezoid: r.pick(2) == 0,
        gyro_bias: (r.pick(2) == 0).then(|| {
            BiasConfig::AtRest(GyroBias {
                startup_s: r.range(0.0, 2.0),
                online_tau_s: (r.pick(2) == 0).then(|| r.range(1.0, 50.0)),
                ..GyroBias::DEFAULT
            })
        }),
        accel_gate_g: (r.pick(3) == 0).then(|| r.range(0.05, 0.5)),
        accel_lpf: match r.pick(4) {
            0 => Some(LowPass::FirstOrder(r.range(0.1, 3.0))),
            1 => Some(LowPass::SecondOrder(r.range(0.1, 3.0))),
            _ => None,
        },
        ..Config::ARTICLE
    }
    .with_stages_of(r)
}

/// The later stages, each on at random (one bias stage at most).
trait WithStages {
    fn with_stages_of(self, r: &mut Rng) -> Self;
}
impl WithStages for Config {
    fn with_stages_of(mut self, r: &mut Rng) -> Self {
        if self.gyro_bias.is_none() && r.pick(3) == 0 {
            self.gyro_bias = Some(inclino::stages::BiasTracking::DEFAULT.into());
        }
        if r.pick(3) == 0 {
            self.rejection = Some(inclino::stages::Rejection::DEFAULT);
        }
        if r.pick(3) == 0 {
            self.sensor_range = Some(inclino::stages::SensorRange::DEFAULT);
        }
        self
    }
}

/// The time constant of a configuration's weight at rate `hz`, s.
fn tau_s(cfg: &Config, hz: f64) -> f64 {
    match cfg.weight {
        Weight::WGyro(w) => (1.0 + w) / hz,
        Weight::TimeConstant(t) => t.max(1.0 / hz),
    }
}

/// Whether the configuration has a bias stage that corrects the tilt at rest.
fn rests(cfg: &Config) -> bool {
    match cfg.gyro_bias {
        Some(BiasConfig::AtRest(b)) => b.tilt_tau_at_rest_s.is_some(),
        Some(BiasConfig::Tracking(b)) => b.tilt_tau_at_rest_s.is_some(),
        None => false,
    }
}

#[derive(Default)]
struct Tally {
    steps: u64,
    sequences: u64,
    recover_max_over_bound: f64,
    recover_max_over_aim: f64,
    recover_worst_s: f64,
    /// The same, over the configurations with a bias stage whose rest detector corrects
    /// the tilt at rest.
    rest_over_aim: f64,
    rest_sequences: u64,
    not_recovered: u64,
}

fn angle_deg(v: [f64; 3], w: [f64; 3]) -> f64 {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    ((v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) / n)
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

fn unit_bound<T: Scalar>() -> f64 {
    match T::FORMAT {
        Format::Fixed { frac, .. } => 4.0 * 2f64.powi(-(frac as i32)),
        Format::F32 => 16.0 * f32::EPSILON as f64,
        Format::F64 => 16.0 * f64::EPSILON,
    }
}

/// One hostile input sample of class `class` at step `i`.
fn hostile<T: Scalar>(r: &mut Rng, class: u64, i: usize) -> ([T; 3], [T; 3]) {
    let bits = |r: &mut Rng| T::from_raw(r.u64() as i64);
    let phys = |r: &mut Rng, lim: f64| T::from_f64(r.range(-lim, lim));
    match class {
        0 => ([bits(r), bits(r), bits(r)], [bits(r), bits(r), bits(r)]),
        1 => (
            [phys(r, 16.0), phys(r, 16.0), phys(r, 16.0)],
            [phys(r, 35.0), phys(r, 35.0), phys(r, 35.0)],
        ),
        2 => {
            // A spin at 30 rad/s about z, with gravity along x turning in the sensor frame.
            let a = 30.0 * i as f64 * 0.005;
            (
                [
                    T::from_f64(a.cos()),
                    T::from_f64(-a.sin()),
                    T::from_f64(0.1),
                ],
                [T::ZERO, T::ZERO, T::from_f64(30.0)],
            )
        }
        3 => {
            if i.is_multiple_of(2) {
                ([bits(r), bits(r), bits(r)], [bits(r), bits(r), bits(r)])
            } else {
                ([T::ZERO, T::ZERO, T::ONE], [T::ZERO; 3])
            }
        }
        _ => {
            // A saturated burst: the largest rates and accelerations the type holds.
            let big = T::from_f64(1e300);
            ([big, big.neg_s(), big], [big, big, big.neg_s()])
        }
    }
}

fn check_output<T: Scalar>(
    out: &inclino::Output<T>,
    accel: [T; 3],
    gyro: [T; 3],
    was_init: bool,
) -> Result<(), String> {
    let v = out.rest.map(|c| c.to_f64());
    if !v.iter().all(|c| c.is_finite()) {
        return Err(format!("non-finite Rest {v:?}"));
    }
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if (n - 1.0).abs() > unit_bound::<T>() {
        return Err(format!(
            "| |Rest| - 1 | = {:e} > {:e}",
            (n - 1.0).abs(),
            unit_bound::<T>()
        ));
    }
    let accel_bad = T::normalize3(accel).is_none();
    if out.accel_rejected() != accel_bad {
        return Err(format!(
            "accel_rejected = {} for {accel:?}",
            out.accel_rejected()
        ));
    }
    let gyro_bad = !gyro.iter().all(|g| g.is_finite());
    if out.gyro_rejected() != gyro_bad {
        return Err(format!(
            "gyro_rejected = {} for {gyro:?}",
            out.gyro_rejected()
        ));
    }
    if was_init && !out.initialized() {
        return Err("initialized fell".into());
    }
    Ok(())
}

fn soak<T: Scalar>(name: &str, steps: u64, seed: u64) -> Result<Tally, String> {
    let mut r = Rng(seed
        ^ name
            .bytes()
            .fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(b as u64)));
    let mut t = Tally::default();
    while t.steps < steps {
        let cfg = random_config(&mut r);
        let Ok(mut est) = cfg.build::<T>() else {
            continue; // a setting the type cannot hold: a ConfigError, as documented
        };
        let hz = [50.0, 100.0, 285.714, 1000.0][r.pick(4) as usize];
        let Ok(dt) = TimeStep::<T>::from_seconds(1.0 / hz) else {
            continue;
        };
        let clock = TickClock::<T>::new(1_000_000).ok();
        let jitter = r.pick(2) == 0;
        let class = r.pick(5);
        for i in 0..2_000 {
            let (a, g) = hostile::<T>(&mut r, class, i);
            let step = match (jitter, &clock) {
                (true, Some(c)) => c
                    .step((1e6 / hz) as u32 + r.pick(21) as u32 - 10)
                    .unwrap_or(dt),
                _ => dt,
            };
            let was = est.is_initialized();
            let out = est.update(a, g, step);
            check_output(&out, a, g, was)
                .map_err(|e| format!("{name} {cfg:?} class {class}: {e}"))?;
        }
        t.steps += 2_000;
        t.sequences += 1;
        // Clean still input: within 1° in how long?
        let up = r.unit();
        let a = up.map(T::from_f64);
        let tau = tau_s(&cfg, hz);
        // The bound of a first-order filter from any angle: the recovery period (1 s),
        // then 60° to 1° (4.2 τ); a first-order low-pass adds its own 4.2 τ to follow the
        // new input. The second-order one decays with a time constant of at most
        // max(2τ, τ_lpf): 4.2 τ more.
        let (lpf, extra) = match cfg.accel_lpf {
            Some(LowPass::FirstOrder(l)) => (l, 0.0),
            Some(LowPass::SecondOrder(l)) => (l, tau),
            None => (0.0, 0.0),
        };
        let bound_s = 1.0 + 4.2 * (tau + extra) + 4.2 * lpf;
        let cap = ((bound_s * 4.0 + 60.0) * hz) as usize;
        let mut recovered = None;
        for i in 0..cap {
            let out = est.update(a, [T::ZERO; 3], dt);
            if angle_deg(out.rest.map(|c| c.to_f64()), up) < 1.0 {
                recovered = Some(i as f64 / hz);
                break;
            }
        }
        match recovered {
            Some(s) => {
                let aim_s = 3.0 * tau + 1.0;
                if s > aim_s && std::env::var_os("SOAK_DEBUG").is_some() {
                    eprintln!(
                        "{name}: slow ({s:.2} s, aim {aim_s:.2} s): {cfg:?} at {hz} Hz, class {class}, bias {:?}",
                        est.gyro_bias().map(|c| c.to_f64())
                    );
                }
                t.recover_worst_s = t.recover_worst_s.max(s);
                t.recover_max_over_bound = t.recover_max_over_bound.max(s / bound_s);
                t.recover_max_over_aim = t.recover_max_over_aim.max(s / aim_s);
                if rests(&cfg) {
                    t.rest_sequences += 1;
                    t.rest_over_aim = t.rest_over_aim.max(s / aim_s);
                }
            }
            None => {
                t.not_recovered += 1;
                let r = est.rest().map(|c| c.to_f64());
                eprintln!(
                    "{name}: not recovered: {cfg:?} at {hz} Hz, class {class}, up {up:?}, Rest {r:?}, bias {:?}",
                    est.gyro_bias().map(|c| c.to_f64())
                );
            }
        }
    }
    Ok(t)
}

macro_rules! all_types {
    ($f:ident, $($t:ty),*) => {
        [$( (stringify!($t), $f::<$t> as fn(&str, u64, u64) -> Result<Tally, String>) ),*]
    };
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let arg = |k: &str| {
        args.iter()
            .position(|a| a == k)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let steps: u64 = arg("--steps")
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000_000);
    let seed: u64 = arg("--seed").and_then(|s| s.parse().ok()).unwrap_or(1);
    let markdown = args.iter().any(|a| a == "--markdown");
    let types = all_types!(
        soak, f32, f64, I16F16, I15F17, I14F18, I13F19, I12F20, I11F21, I10F22, I9F23, I8F24,
        I7F25, I6F26, I5F27, I4F28, I3F29, I8F8, I7F9, I6F10, I5F11, I4F12, I3F13
    );
    println!(
        "| type | steps | sequences | worst recovery, s | worst / (3τ + 1 s) | worst / (1 s + 4.2τ + 4.2τ_lpf) | sequences with the tilt at rest | their worst / (3τ + 1 s) | not recovered |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut bad = false;
    for (name, f) in types {
        match f(name, steps, seed) {
            Ok(t) => {
                println!(
                    "| {name} | {} | {} | {:.2} | {:.2} | {:.2} | {} | {:.2} | {} |",
                    t.steps,
                    t.sequences,
                    t.recover_worst_s,
                    t.recover_max_over_aim,
                    t.recover_max_over_bound,
                    t.rest_sequences,
                    t.rest_over_aim,
                    t.not_recovered
                );
                bad |= t.not_recovered > 0;
            }
            Err(e) => {
                eprintln!("violation: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if !markdown {
        println!("\nseed {seed}, {steps} hostile steps per type");
    }
    if bad {
        eprintln!("some sequences did not recover within 4x the bound + 60 s");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
