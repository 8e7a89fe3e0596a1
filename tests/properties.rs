//! Property tests, for every numeric type:
//! (a) form A equals form B (and their squares agree);
//! (b) |Rest| = 1 after every step of long random sequences;
//! (c) one step from the same state agrees with f64;
//! (d) arbitrary input: no panic, finite unit output.
//!
//! The bounds are in `BOUNDS` below, with the reason for each; docs/PROPERTIES.md
//! publishes the same table. Run with `INCLINO_MEASURE=1` (and `--nocapture`)
//! to print the worst case each property saw.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{angle_deg, article_mode, article_mode_config, coef_of, norm, unit};
use fixed::types::{I16F16, I4F12, I4F28, I6F10, I8F24};
use inclino::{
    Config, ConfigError, DynEstimator, Form, GyroBias, LowPass, ModeConfig, Scalar, TimeStep,
    Weight,
};
use proptest::prelude::*;
use proptest::test_runner::{Config as PtConfig, FileFailurePersistence};

/// Failing cases are saved to (and replayed from) proptest-regressions/, committed.
fn pt_config(cases: u32) -> PtConfig {
    PtConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/properties.txt",
        ))),
        ..PtConfig::default()
    }
}

/// The bounds each property asserts, per type.
#[derive(Debug)]
struct Bounds {
    /// (a) max |FormA − FormB| per component of Rgyro (unit-vector units).
    forms: f64,
    /// (b) max | |Rest| − 1 |.
    unit: f64,
}

// Why these bounds (LSB = 2^-F for a Q format; eps = machine epsilon):
// (a) forms differ only in rounding: each is ~8 roundings of quantities ≤ 2 and
//     one normalization whose conditioning is ≤ 1/thr-free here because the
//     plausible domain keeps |cos| ≥ 0.25 (amplification ≤ 4). So ≈ 32 rounding
//     units: f64 1e-12 (≈ 4500 eps), f32 32 eps ≈ 4e-6,
//     Q: 32 LSB.
// (b) a normalization rounds each component once after a reciprocal square root
//     of ≤ 2 LSB error: ≤ 3 LSB per component, |v| within 4 LSB; floats 4 eps.
// (c) one step compounds the kernel errors (atan2, sin/cos ≤ 2 LSB each), the
//     forms (a), and the final blend and normalization; the resulting direction
//     error is ≤ 64 LSB in radians for Q formats, 64 eps for f32.
const fn q_bounds(frac: i32) -> Bounds {
    let lsb = 1.0 / (1u64 << frac) as f64;
    Bounds {
        forms: 32.0 * lsb,
        unit: 4.0 * lsb,
    }
}
const F64: Bounds = Bounds {
    forms: 1e-12,
    unit: 4.0 * f64::EPSILON,
};
const F32: Bounds = Bounds {
    forms: 32.0 * f32::EPSILON as f64,
    unit: 4.0 * f32::EPSILON as f64,
};

/// Every bit pattern of a type (floats: NaN, infinities, subnormals included).
trait Arb: Sized {
    fn arb() -> BoxedStrategy<Self>;
}
impl Arb for f64 {
    fn arb() -> BoxedStrategy<Self> {
        any::<u64>().prop_map(f64::from_bits).boxed()
    }
}
impl Arb for f32 {
    fn arb() -> BoxedStrategy<Self> {
        any::<u32>().prop_map(f32::from_bits).boxed()
    }
}
impl Arb for I16F16 {
    fn arb() -> BoxedStrategy<Self> {
        any::<i32>().prop_map(I16F16::from_bits).boxed()
    }
}
impl Arb for I4F28 {
    fn arb() -> BoxedStrategy<Self> {
        any::<i32>().prop_map(I4F28::from_bits).boxed()
    }
}
impl Arb for I8F24 {
    fn arb() -> BoxedStrategy<Self> {
        any::<i32>().prop_map(I8F24::from_bits).boxed()
    }
}
impl Arb for I6F10 {
    fn arb() -> BoxedStrategy<Self> {
        any::<i16>().prop_map(I6F10::from_bits).boxed()
    }
}
impl Arb for I4F12 {
    fn arb() -> BoxedStrategy<Self> {
        any::<i16>().prop_map(I4F12::from_bits).boxed()
    }
}

fn measuring() -> bool {
    std::env::var_os("INCLINO_MEASURE").is_some()
}

/// Plausible inputs: a state tilted ≤ 75° from ±z, an accelerometer reading of
/// 0.5..2 g in any direction, rates within ±6 rad/s (inside every format's
/// range), dt from 1 ms to 20 ms, wGyro 0..1000, both forms, trapezoid or not;
/// the rotation mode with or without a time constant and the low-pass.
#[derive(Clone, Debug)]
struct Case {
    rest: [f64; 3],
    acc: [f64; 3],
    gyro: [f64; 3],
    prev: [f64; 3],
    dt: f64,
    w: f64,
    form: Form,
    trapezoid: bool,
    rotation: bool,
    time_constant: Option<f64>,
    lpf: Option<f64>,
}

fn plausible() -> impl Strategy<Value = Case> {
    (
        (0.0..75f64.to_radians(), -3.2..3.2f64, any::<bool>()),
        (0.0..std::f64::consts::PI, -3.2..3.2f64, 0.5..2.0f64),
        prop::array::uniform3(-6.0..6.0f64),
        prop::array::uniform3(-6.0..6.0f64),
        (0.001..0.02f64, 0.0..1000.0f64, any::<bool>(), any::<bool>()),
        (
            any::<bool>(),
            prop::option::of(0.05..5.0f64),
            prop::option::of(0.05..5.0f64),
        ),
    )
        .prop_map(
            |(
                (t, az, down),
                (at, aaz, g),
                gyro,
                prev,
                (dt, w, b, trapezoid),
                (rot, time_constant, lpf),
            )| {
                let mut rest = unit(t, az);
                if down {
                    rest[2] = -rest[2];
                }
                Case {
                    rest,
                    acc: unit(at, aaz).map(|c| c * g),
                    gyro,
                    prev,
                    dt,
                    w,
                    form: if b { Form::CotSec } else { Form::SinTan },
                    trapezoid,
                    rotation: rot,
                    time_constant,
                    lpf,
                }
            },
        )
}

/// Rounds a case to what type `T` can hold, so the f64 reference starts from
/// exactly the same state and inputs.
fn in_type<T: Scalar>(c: &Case) -> Case {
    let r = |x: f64| T::from_f64(x).to_f64();
    // The state is normalized in T first (what T's estimator would hold).
    let mut est = Config::default().build::<T>().unwrap();
    est.set_state(c.rest.map(T::from_f64), [T::ZERO; 3]);
    Case {
        rest: est.rest().map(T::to_f64),
        acc: c.acc.map(r),
        gyro: c.gyro.map(r),
        prev: c.prev.map(r),
        ..c.clone()
    }
}

/// The weight of a case: the time constant when there is one, else `wGyro`.
fn weight(w: f64, time_constant: Option<f64>) -> Weight {
    match time_constant {
        Some(tau) => Weight::TimeConstant(tau),
        None => Weight::WGyro(w),
    }
}

fn estimator<T: Scalar>(c: &Case) -> (DynEstimator<T>, TimeStep<T>) {
    let cfg = Config {
        mode: if c.rotation {
            ModeConfig::Rotation
        } else {
            article_mode_config(c.form, 0.01)
        },
        weight: weight(c.w, c.time_constant),
        accel_lpf: c.lpf.map(LowPass::FirstOrder),
        trapezoid: c.trapezoid,
        ..Config::default()
    };
    let mut est = cfg.build::<T>().unwrap();
    assert!(est.set_state(c.rest.map(T::from_f64), c.prev.map(T::from_f64)));
    (est, TimeStep::from_seconds(c.dt).unwrap())
}

/// (a): Rgyro by both forms from the same state (the article's mode whatever the
/// case's mode); returns the worst component difference and the worst difference of squares.
fn forms_gap<T: Scalar>(c: &Case) -> (f64, f64) {
    let a = estimator::<T>(&Case {
        form: Form::SinTan,
        rotation: false,
        ..c.clone()
    });
    let b = estimator::<T>(&Case {
        form: Form::CotSec,
        rotation: false,
        ..c.clone()
    });
    let rates = [c.gyro[1], c.gyro[0]].map(T::from_f64);
    let rgyro = |(est, dt): &(DynEstimator<T>, TimeStep<T>)| {
        article_mode(est).rgyro(est.rest(), rates, coef_of(*dt))
    };
    match (rgyro(&a), rgyro(&b)) {
        (Some(x), Some(y)) => {
            let mut gap: f64 = 0.0;
            let mut sq: f64 = 0.0;
            for k in 0..3 {
                let (x, y) = (x[k].to_f64(), y[k].to_f64());
                gap = gap.max((x - y).abs());
                sq = sq.max((x * x - y * y).abs());
            }
            (gap, sq)
        }
        (None, None) => (0.0, 0.0),
        _ => (f64::INFINITY, f64::INFINITY),
    }
}

/// (c): one step in T and in f64 from the same (T-representable) state and input.
fn step_gap_deg<T: Scalar>(c: &Case) -> f64 {
    let c = in_type::<T>(c);
    let (mut et, dtt) = estimator::<T>(&c);
    let (mut ef, dtf) = estimator::<f64>(&c);
    let ot = et.update(c.acc.map(T::from_f64), c.gyro.map(T::from_f64), dtt);
    let of = ef.update(c.acc, c.gyro, dtf);
    assert_eq!(
        ot.fallback(),
        of.fallback(),
        "a plausible case took a different branch"
    );
    angle_deg(ot.rest.map(T::to_f64), of.rest)
}

/// (b): the worst | |Rest| − 1 | over a sequence of steps.
fn unit_gap<T: Scalar>(c: &Case, seq: &[([f64; 3], [f64; 3])]) -> f64 {
    let (mut est, dt) = estimator::<T>(c);
    let mut worst: f64 = 0.0;
    for (acc, gyro) in seq {
        let out = est.update(acc.map(T::from_f64), gyro.map(T::from_f64), dt);
        worst = worst.max((norm(out.rest.map(T::to_f64)) - 1.0).abs());
    }
    worst
}

/// Builds an arbitrary configuration. A gate beyond the type's range is rejected, and must
/// be ([`ConfigError::NotRepresentable`]); the case then runs with the widest gate the type
/// holds.
fn build_any<T: Scalar>(cfg: &Config) -> Result<DynEstimator<T>, TestCaseError> {
    match cfg.build::<T>() {
        Ok(est) => Ok(est),
        Err(e) => {
            let max = T::from_f64(f64::MAX).to_f64();
            let gate = cfg.accel_gate_g.unwrap_or(0.0);
            prop_assert_eq!(e, ConfigError::NotRepresentable, "{:?}", cfg);
            prop_assert!(gate > max, "rejected {:?}: {:?}", cfg, e);
            let widest = Config {
                accel_gate_g: Some(max),
                ..*cfg
            };
            Ok(widest.build::<T>().unwrap())
        }
    }
}

fn sequence() -> impl Strategy<Value = Vec<([f64; 3], [f64; 3])>> {
    prop::collection::vec(
        (
            (0.0..std::f64::consts::PI, -3.2..3.2f64, 0.0..2.5f64),
            prop::array::uniform3(-6.0..6.0f64),
        )
            .prop_map(|((t, az, g), gyro)| (unit(t, az).map(|c| c * g), gyro)),
        200..400,
    )
}

macro_rules! properties {
    ($name:ident, $t:ty, $bounds:expr) => {
        mod $name {
            use super::*;
            const B: Bounds = $bounds;

            proptest! {
                #![proptest_config(pt_config(2000))]

                #[test]
                fn a_form_a_equals_form_b(c in plausible()) {
                    let (gap, sq) = forms_gap::<$t>(&c);
                    if measuring() { eprintln!("measure {} forms {gap:e} squares {sq:e}", stringify!($name)); }
                    prop_assert!(gap <= B.forms, "gap {gap:e} > {:e}", B.forms);
                    prop_assert!(sq <= 2.0 * B.forms, "squares {sq:e}");
                }

                #[test]
                fn d_arbitrary_input_never_panics(
                    acc in prop::array::uniform3(<$t>::arb()),
                    gyro in prop::array::uniform3(<$t>::arb()),
                    first in prop::array::uniform3(<$t>::arb()),
                    dt in 1e-6..1.0f64,
                    w in 0.0..1e9f64,
                    thr in 0.0..0.999f64,
                    form in any::<bool>(),
                    trapezoid in any::<bool>(),
                    rot in any::<bool>(),
                    extras in (prop::option::of(1e-3..1e3f64), prop::option::of(1e-3..1e3f64), prop::option::of(1e-3..10.0f64), any::<bool>()),
                    second in any::<bool>(),
                ) {
                    let (time_constant_s, accel_lpf_s, accel_gate_g, bias) = extras;
                    let form = if form { Form::CotSec } else { Form::SinTan };
                    let cfg = Config {
                        mode: if rot { ModeConfig::Rotation } else { article_mode_config(form, thr) },
                        weight: weight(w, time_constant_s),
                        trapezoid, accel_gate_g,
                        accel_lpf: accel_lpf_s.map(|t| if second { LowPass::SecondOrder(t) } else { LowPass::FirstOrder(t) }),
                        gyro_bias: bias.then(|| GyroBias::default().into()),
                        ..Config::ARTICLE
                    };
                    let mut est = build_any::<$t>(&cfg)?;
                    let dt = TimeStep::from_seconds(dt).unwrap();
                    for (a, g) in [(first, gyro), (acc, gyro), (acc, first), (first, acc)] {
                        let out = est.update(a, g, dt);
                        let r = out.rest.map(<$t>::to_f64);
                        prop_assert!(r.iter().all(|x| x.is_finite()));
                        let n = norm(r);
                        prop_assert!((n - 1.0).abs() <= B.unit, "|Rest| = {n}");
                        let _ = est.inclination();
                        let _ = est.projection_angles();
                    }
                }
            }

            proptest! {
                #![proptest_config(pt_config(64))]

                #[test]
                fn b_rest_stays_unit_over_long_sequences(c in plausible(), seq in sequence()) {
                    let gap = unit_gap::<$t>(&c, &seq);
                    if measuring() { eprintln!("measure {} unit {gap:e}", stringify!($name)); }
                    prop_assert!(gap <= B.unit, "| |Rest| - 1 | = {gap:e} > {:e}", B.unit);
                }
            }
        }
    };
}

/// (c), for every type but f64, the reference: `$bound` is the largest angle
/// between one step in the type and in f64 from the same state, degrees.
macro_rules! agrees_with_f64 {
    ($name:ident, $t:ty, $bound:expr) => {
        mod $name {
            use super::*;

            proptest! {
                #![proptest_config(pt_config(2000))]

                #[test]
                fn c_one_step_agrees_with_f64(c in plausible()) {
                    let bound: f64 = $bound;
                    let gap = step_gap_deg::<$t>(&c);
                    if measuring() { eprintln!("measure {} step {gap:e} deg", stringify!($name)); }
                    prop_assert!(gap <= bound, "gap {gap:e} deg > {bound:e}");
                }
            }
        }
    };
}

/// 64 LSB of angle (64 eps for f32), degrees.
const fn step_bound_deg(lsb: f64) -> f64 {
    64.0 * lsb * 57.29577951308232
}

agrees_with_f64!(f32_props_c, f32, step_bound_deg(f32::EPSILON as f64));
agrees_with_f64!(
    i16f16_props_c,
    I16F16,
    step_bound_deg(1.0 / (1u64 << 16) as f64)
);
agrees_with_f64!(
    i4f28_props_c,
    I4F28,
    step_bound_deg(1.0 / (1u64 << 28) as f64)
);
agrees_with_f64!(
    i4f12_props_c,
    I4F12,
    step_bound_deg(1.0 / (1u64 << 12) as f64)
);
agrees_with_f64!(
    i8f24_props_c,
    I8F24,
    step_bound_deg(1.0 / (1u64 << 24) as f64)
);
agrees_with_f64!(
    i6f10_props_c,
    I6F10,
    step_bound_deg(1.0 / (1u64 << 10) as f64)
);

properties!(f64_props, f64, F64);
properties!(f32_props, f32, F32);
properties!(i16f16_props, I16F16, q_bounds(16));
properties!(i4f28_props, I4F28, q_bounds(28));
properties!(i4f12_props, I4F12, q_bounds(12));
properties!(i8f24_props, I8F24, q_bounds(24));
properties!(i6f10_props, I6F10, q_bounds(10));
