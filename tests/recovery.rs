//! Recovery from bad states: the estimator never gets stuck, whatever came before.
//!
//! Each test drives the estimator into a state an adversarial input sequence reaches (an
//! overflowed low-pass, the antipode, a saturated burst), then feeds clean still data and
//! asserts the estimate comes back within 1°.

use fixed::types::{I16F16, I4F12, I5F11, I6F10};
use inclino::{Config, LowPass, ModeConfig, Scalar, TimeStep, Weight};

fn angle_deg<T: Scalar>(v: [T; 3], w: [f64; 3]) -> f64 {
    let v = v.map(|c| c.to_f64());
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let d = (v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) / n;
    d.clamp(-1.0, 1.0).acos().to_degrees()
}

fn q<T: Scalar>(v: [f64; 3]) -> [T; 3] {
    v.map(T::from_f64)
}

/// Steps of clean still input `up` (gyro zero) until the estimate is within 1° of it.
fn steps_to_recover<T: Scalar>(
    est: &mut inclino::DynEstimator<T>,
    up: [f64; 3],
    dt: TimeStep<T>,
    max: usize,
) -> Option<usize> {
    for i in 0..max {
        let out = est.update(q(up), [T::ZERO; 3], dt);
        if angle_deg(out.rest, up) < 1.0 {
            return Some(i);
        }
    }
    None
}

/// A huge gyro sample, or accelerometer samples at the float maximum, used to overflow
/// the low-passed accelerometer of a float build and lose the accelerometer for good.
#[test]
fn float_low_pass_recovers_from_overflow() {
    let up = [0.5, 0.0, 0.866_025_403_784_438_6];
    let dt = TimeStep::<f32>::from_seconds(0.01).unwrap();
    // A gyro sample of 1e20 rad/s.
    let mut est = Config::ROTATION.build::<f32>().unwrap();
    est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
    est.update([0.0, 0.0, 1.0], [1e20, 0.0, 0.0], dt);
    let n = steps_to_recover(&mut est, up, dt, 100_000);
    assert!(
        n.is_some_and(|n| n < 1_000),
        "after a 1e20 rad/s sample: {n:?} steps"
    );
    // Two accelerometer samples at ±f32::MAX.
    let mut est = Config::ROTATION.build::<f32>().unwrap();
    est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
    est.update([f32::MAX, 0.0, 0.0], [0.0; 3], dt);
    est.update([-f32::MAX, 0.0, 0.0], [0.0; 3], dt);
    let n = steps_to_recover(&mut est, up, dt, 100_000);
    assert!(
        n.is_some_and(|n| n < 1_000),
        "after ±MAX samples: {n:?} steps"
    );
}

/// A sustained spin at 35 rad/s, 50 Hz, with the gate on so the low-pass only turns: its
/// second-order turn grows it by about 3 % a step. It must come back afterwards.
#[test]
fn float_low_pass_recovers_after_a_long_fast_spin() {
    let cfg = Config {
        accel_gate_g: Some(0.1),
        ..Config::ROTATION
    };
    let dt = TimeStep::<f32>::from_hz(50).unwrap();
    let mut est = cfg.build::<f32>().unwrap();
    est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
    for _ in 0..3_000 {
        // A centripetal 2 g on top of gravity: gated out.
        est.update([2.0, 0.0, 1.0], [0.0, 0.0, 35.0], dt);
    }
    let up = [0.0, 0.0, 1.0];
    let n = steps_to_recover(&mut est, up, dt, 10_000);
    // Within 5 s at 50 Hz (250 steps; the preset's τ = 2 s and its bias stage's tilt at rest
    // bring it back sooner: measured 0, the gate kept the state).
    assert!(n.is_some_and(|n| n <= 250), "{n:?} steps");
}

/// With the accelerometer rejected (free fall), the rotation mode turns by the measured
/// angle, whatever the weight.
#[test]
fn rotation_turns_by_the_full_angle_without_accelerometer() {
    for w in [1.0, 10.0, 100.0] {
        let cfg = Config {
            mode: ModeConfig::Rotation,
            weight: Weight::WGyro(w),
            ..Config::ARTICLE
        };
        let mut est = cfg.build::<f64>().unwrap();
        let dt = TimeStep::<f64>::from_seconds(0.001).unwrap();
        est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
        // 1 rad about x in 1000 steps, accelerometer zero (rejected).
        for _ in 0..1000 {
            est.update([0.0; 3], [1.0, 0.0, 0.0], dt);
        }
        let r = est.rest();
        // dR/dt = −ω × R: R turns from +z toward +y.
        let turned = r[1].atan2(r[2]);
        assert!(
            (turned - 1.0).abs() < 1e-4,
            "w = {w}: turned {turned} rad of 1"
        );
    }
}

/// One bad first sample (upside down), then a noisy device at rest upright: the antipode
/// must not be an equilibrium in any fixed-point format.
#[test]
fn rotation_leaves_the_antipode() {
    fn run<T: Scalar>() -> Option<usize> {
        let mut est = Config::ROTATION.build::<T>().ok()?;
        let dt = TimeStep::<T>::from_hz(100).ok()?;
        est.update(q([0.0, 0.0, -1.0]), [T::ZERO; 3], dt);
        // A small deterministic noise on the accelerometer, zero gyro.
        let mut s = 1u32;
        for i in 0..100_000 {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let n = (s >> 8) as f64 / (1u32 << 24) as f64 - 0.5;
            let out = est.update(q([0.004 * n, -0.004 * n, 1.0]), [T::ZERO; 3], dt);
            if angle_deg(out.rest, [0.0, 0.0, 1.0]) < 1.0 {
                return Some(i);
            }
        }
        None
    }
    // τ = 2 s, low-pass 1.5 s, bias start-up 1 s: the bias stage's tilt at rest turns the
    // estimate over in about 1 s (measured 97 to 110 steps), within 10 s.
    for (name, n) in [
        ("f32", run::<f32>()),
        ("I16F16", run::<I16F16>()),
        ("I6F10", run::<I6F10>()),
        ("I5F11", run::<I5F11>()),
        ("I4F12", run::<I4F12>()),
    ] {
        assert!(n.is_some_and(|n| n <= 1_000), "{name}: {n:?} steps");
    }
}

/// Float normalization saturates instead of returning an infinite norm.
#[test]
fn float_accel_norm_is_finite_for_huge_samples() {
    let mut est = Config::ARTICLE.build::<f32>().unwrap();
    let dt = TimeStep::<f32>::from_hz(100).unwrap();
    let out = est.update([f32::MAX, f32::MAX, 0.0], [0.0; 3], dt);
    assert!(out.accel_norm.is_finite() && out.accel_norm == f32::MAX);
}

/// A start-up time of −0.0 s is 0 s.
#[test]
fn negative_zero_startup_is_accepted() {
    let cfg = Config {
        gyro_bias: Some(
            inclino::GyroBias {
                startup_s: -0.0,
                ..inclino::GyroBias::DEFAULT
            }
            .into(),
        ),
        ..Config::ROTATION
    };
    assert!(cfg.build::<I4F12>().is_ok());
    assert!(cfg.build::<f64>().is_ok());
}

/// Estimators are `Send` and `Sync` in generic code.
#[test]
fn estimators_are_send_and_sync() {
    fn check<X: Send + Sync>() {}
    fn generic<T: Scalar>() {
        check::<inclino::DynEstimator<T>>();
        check::<inclino::presets::Tuned<T>>();
    }
    generic::<f32>();
    generic::<I6F10>();
}

/// The article's mode in fixed point near the horizon, upside down, with clean still
/// input: it must come back (it used to lock 92° off in I4F12 at wGyro 50).
#[test]
fn article_mode_leaves_the_horizon() {
    fn run<T: Scalar>(w: f64) -> Option<usize> {
        let cfg = Config {
            weight: Weight::WGyro(w),
            ..Config::ARTICLE
        };
        let mut est = cfg.build::<T>().ok()?;
        let dt = TimeStep::<T>::from_hz(100).ok()?;
        est.set_state(q([0.6124, 0.6124, -0.5]), [T::ZERO; 3]);
        steps_to_recover(&mut est, [0.0, 0.0, 1.0], dt, 100_000)
    }
    for w in [10.0, 50.0, 200.0] {
        // The bound of a first-order filter of τ = T·(1 + w) (tan(θ/2) decays as e^(−t/τ)):
        // from 120° to the recovery angle (60°), or the recovery period (1 s) if that is
        // sooner, then from 60° to 1°; 2 % and 2 steps of margin.
        let tau_steps = 1.0 + w;
        let to_60 = (120f64.to_radians() / 2.0).tan().ln() - (30f64.to_radians()).tan().ln();
        let to_1 = (30f64.to_radians()).tan().ln() - (0.5f64.to_radians()).tan().ln();
        let limit = ((to_60 * tau_steps).min(100.0) + to_1 * tau_steps) * 1.02 + 2.0;
        let limit = limit as usize;
        for (name, n) in [
            ("f32", run::<f32>(w)),
            ("I16F16", run::<I16F16>(w)),
            ("I4F12", run::<I4F12>(w)),
            ("I6F10", run::<I6F10>(w)),
        ] {
            assert!(
                n.is_some_and(|n| n <= limit),
                "w = {w}, {name}: {n:?} steps (limit {limit})"
            );
        }
    }
}

/// The dead band at rest: from 10° off, clean still input brings the estimate within 2 LSB
/// of angle of the truth.
#[test]
fn dead_band_at_rest_is_two_lsb() {
    fn run<T: Scalar>(cfg: Config, lsb_rad: f64) -> (f64, f64) {
        let Ok(mut est) = cfg.build::<T>() else {
            return (f64::NAN, 0.0);
        };
        let Ok(dt) = TimeStep::<T>::from_hz(100) else {
            return (f64::NAN, 0.0);
        };
        let a = 10f64.to_radians();
        est.set_state(q([a.sin(), 0.0, a.cos()]), [T::ZERO; 3]);
        let mut last = 0.0;
        for _ in 0..20_000 {
            last = angle_deg(
                est.update(q([0.0, 0.0, 1.0]), [T::ZERO; 3], dt).rest,
                [0.0, 0.0, 1.0],
            );
        }
        (last, 2.0 * lsb_rad.to_degrees())
    }
    let rot = Config {
        mode: ModeConfig::Rotation,
        ..Config::ARTICLE
    };
    for (label, cfg) in [
        ("article", Config::ARTICLE),
        ("rotation", rot),
        ("tuned", Config::ROTATION),
    ] {
        for (name, (got, bound)) in [
            ("I16F16", run::<I16F16>(cfg, 2f64.powi(-16))),
            ("I4F12", run::<I4F12>(cfg, 2f64.powi(-12))),
            ("I5F11", run::<I5F11>(cfg, 2f64.powi(-11))),
            ("I6F10", run::<I6F10>(cfg, 2f64.powi(-10))),
        ] {
            assert!(
                got <= bound,
                "{label} {name}: {got:.4}° left at rest (bound {bound:.4}°)"
            );
        }
    }
}

/// With a bias stage, whose rest detector corrects the tilt at rest, clean still input
/// brings the estimate within 1° in at most 3 time constants of the weight plus 1 s, from
/// each state hostile input reaches, in every mode and every type with at least 10
/// fractional bits.
#[test]
fn tilt_at_rest_recovers_within_three_tau_plus_one_second() {
    use inclino::stages::{BiasTracking, Rejection};
    use inclino::{AxisMap, BiasConfig, Form, GyroBias};

    /// The four states: an upside-down first sample; the article's horizon upside down;
    /// hostile bit patterns alternating with good samples; a saturated burst.
    fn drive<T: Scalar>(est: &mut inclino::DynEstimator<T>, state: usize, dt: TimeStep<T>) {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut bits = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            T::from_raw(s as i64)
        };
        match state {
            0 => {
                est.update(q([0.0, 0.0, -1.0]), [T::ZERO; 3], dt);
            }
            1 => {
                est.update(q([0.0, 0.0, 1.0]), [T::ZERO; 3], dt);
                est.set_state(q([0.6124, 0.6124, -0.5]), [T::ZERO; 3]);
            }
            2 => {
                for i in 0..2_000 {
                    if i % 2 == 0 {
                        est.update([bits(), bits(), bits()], [bits(), bits(), bits()], dt);
                    } else {
                        est.update(q([0.0, 0.0, 1.0]), [T::ZERO; 3], dt);
                    }
                }
            }
            _ => {
                let big = T::from_f64(1e300);
                for _ in 0..2_000 {
                    est.update([big, big.neg_s(), big], [big, big, big.neg_s()], dt);
                }
            }
        }
    }
    fn run<T: Scalar>(name: &str) -> usize {
        let modes = [
            ModeConfig::Rotation,
            ModeConfig::Article {
                form: Form::SinTan,
                rz_threshold: 0.01,
                axis_map: AxisMap::RIGHT_HANDED,
            },
            ModeConfig::Article {
                form: Form::CotSec,
                rz_threshold: 0.01,
                axis_map: AxisMap::RIGHT_HANDED,
            },
        ];
        let biases: [BiasConfig; 2] = [GyroBias::DEFAULT.into(), BiasTracking::DEFAULT.into()];
        let hz = 100u32;
        let mut cases = 0;
        for mode in modes {
            for bias in biases {
                for (weight, tau_s) in [
                    (Weight::WGyro(10.0), 11.0 / hz as f64),
                    (Weight::TimeConstant(1.0), 1.0),
                    (Weight::WGyro(200.0), 201.0 / hz as f64),
                ] {
                    for (lpf, rejection) in [(None, None), (Some(1.5), Some(Rejection::DEFAULT))] {
                        let cfg = Config {
                            mode,
                            weight,
                            gyro_bias: Some(bias),
                            accel_lpf: lpf.map(LowPass::FirstOrder),
                            rejection,
                            ..Config::ARTICLE
                        };
                        for state in 0..4 {
                            let mut est = cfg.build::<T>().unwrap();
                            let dt = TimeStep::<T>::from_hz(hz).unwrap();
                            drive(&mut est, state, dt);
                            let up = [0.48, -0.6, 0.64];
                            let limit = ((3.0 * tau_s + 1.0) * hz as f64) as usize;
                            let n = steps_to_recover(&mut est, up, dt, 100 * limit);
                            assert!(
                                n.is_some_and(|n| n <= limit),
                                "{name} {cfg:?}, state {state}: {n:?} steps (limit {limit})"
                            );
                            cases += 1;
                        }
                    }
                }
            }
        }
        cases
    }
    let cases = run::<f32>("f32")
        + run::<f64>("f64")
        + run::<I16F16>("I16F16")
        + run::<I6F10>("I6F10")
        + run::<I5F11>("I5F11")
        + run::<I4F12>("I4F12");
    assert_eq!(cases, 6 * 3 * 2 * 3 * 2 * 4);
}

/// The rest detector's outcome is flagged, and only with a bias stage that corrects the
/// tilt at rest.
#[test]
fn at_rest_is_flagged_only_with_the_tilt_at_rest() {
    use inclino::{BiasConfig, GyroBias};
    let dt = TimeStep::<f64>::from_hz(100).unwrap();
    let with = Config {
        gyro_bias: Some(GyroBias::DEFAULT.into()),
        ..Config::ROTATION
    };
    let without = Config {
        gyro_bias: Some(BiasConfig::AtRest(GyroBias {
            tilt_tau_at_rest_s: None,
            ..GyroBias::DEFAULT
        })),
        ..Config::ROTATION
    };
    let count = |cfg: Config| {
        let mut est = cfg.build::<f64>().unwrap();
        (0..200)
            .filter(|_| est.update([0.0, 0.0, 1.0], [0.0; 3], dt).at_rest())
            .count()
    };
    // Still for 2 s at 100 Hz: the detector counts 0.01 s as 655/65536 s per step and
    // needs 0.5 s (32,768/65,536), so it holds from the 51st step: 150 of the 200.
    assert_eq!(count(with), 150);
    assert_eq!(count(without), 0);
    assert_eq!(
        count(Config {
            gyro_bias: None,
            ..Config::ROTATION
        }),
        0
    );
    // A time constant that is not > 0 is a configuration error in both bias stages.
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let at_rest = Config {
            gyro_bias: Some(BiasConfig::AtRest(GyroBias {
                tilt_tau_at_rest_s: Some(t),
                ..GyroBias::DEFAULT
            })),
            ..Config::ROTATION
        };
        assert_eq!(
            at_rest.build::<f64>().err(),
            Some(inclino::ConfigError::GyroBias)
        );
        let tracking = Config {
            gyro_bias: Some(BiasConfig::Tracking(inclino::stages::BiasTracking {
                tilt_tau_at_rest_s: Some(t),
                ..inclino::stages::BiasTracking::DEFAULT
            })),
            ..Config::ROTATION
        };
        assert_eq!(
            tracking.build::<f64>().err(),
            Some(inclino::ConfigError::BiasTracking)
        );
    }
}
