//! The estimator on hand-made cases: initialization, tracking a rotation,
//! the fallback, agreement with the article evaluated literally, bad input.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{
    angle_deg, article_mode, article_mode_config, coef_of, literal_rgyro, literal_step, norm, unit,
};
use fixed::types::{I16F16, I4F12, I4F28};
use inclino::{
    AxisMap, Config, ConfigError, Form, GyroChannel, ModeConfig, Scalar, TimeStep, Weight,
};

fn to<T: Scalar>(v: [f64; 3]) -> [T; 3] {
    v.map(T::from_f64)
}
fn back<T: Scalar>(v: [T; 3]) -> [f64; 3] {
    v.map(T::to_f64)
}

#[test]
fn first_valid_sample_initializes_the_state() {
    let mut est = Config::default().build::<f64>().unwrap();
    let dt = TimeStep::from_seconds(0.01).unwrap();
    assert!(!est.is_initialized());
    let out = est.update([0.0; 3], [0.0; 3], dt);
    assert!(out.accel_rejected() && !out.initialized());
    assert_eq!(est.rest(), [0.0, 0.0, 1.0]);
    let out = est.update([0.0, 3.0, 4.0], [0.0; 3], dt);
    assert!(out.initialized() && !out.accel_rejected());
    assert_eq!(out.rest, [0.0, 0.6, 0.8]);
    assert_eq!(out.accel_norm, 5.0);
}

/// A device turning about its y axis at a constant rate, with a perfect
/// accelerometer: every type tracks the true direction.
fn tracks_rotation<T: Scalar>(form: Form, tol_deg: f64) {
    let rate = 0.5; // rad/s about +y
    let dt_s = 0.01;
    let cfg = Config {
        mode: article_mode_config(form, 0.01),
        ..Config::default()
    };
    let mut est = cfg.build::<T>().unwrap();
    let dt = TimeStep::from_seconds(dt_s).unwrap();
    let mut worst: f64 = 0.0;
    for n in 0..200 {
        // Up in the sensor frame for a rotation of rate*t about +y: dR/dt = -w x R.
        let th = rate * dt_s * n as f64;
        let up = [-th.sin(), 0.0, th.cos()];
        let out = est.update(to::<T>(up), to::<T>([0.0, rate, 0.0]), dt);
        assert!(!out.fallback());
        worst = worst.max(angle_deg(back(out.rest), up));
    }
    assert!(
        worst < tol_deg,
        "{} {form:?}: worst {worst} deg",
        core::any::type_name::<T>()
    );
}

#[test]
fn every_type_tracks_a_rotation() {
    for form in [Form::SinTan, Form::CotSec] {
        tracks_rotation::<f64>(form, 1e-6);
        tracks_rotation::<f32>(form, 1e-3);
        tracks_rotation::<I4F28>(form, 1e-3);
        tracks_rotation::<I16F16>(form, 0.05);
        tracks_rotation::<I4F12>(form, 0.5);
    }
}

#[test]
fn gyro_alone_integrates_the_rate_with_the_right_sign() {
    // wGyro huge: the gyro path alone. After 1 s at 0.3 rad/s about +x, up has
    // turned by 0.3 rad toward +y (dR/dt = -w x R: R_y grows for w_x > 0).
    let cfg = Config {
        weight: Weight::WGyro(1e12),
        ..Config::default()
    };
    let mut est = cfg.build::<f64>().unwrap();
    let dt = TimeStep::from_seconds(0.001).unwrap();
    est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
    for _ in 0..1000 {
        est.update([0.0, 0.0, 1.0], [0.3, 0.0, 0.0], dt);
    }
    let r = est.rest();
    assert!((r[1].atan2(r[2]) - 0.3).abs() < 1e-6, "{r:?}");
}

#[test]
fn library_f64_equals_the_article_evaluated_literally() {
    // One step from the same state, over a grid of states and rates, both forms.
    let dt = 0.01;
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for form in [Form::SinTan, Form::CotSec] {
        let thr = 0.01;
        let cfg = Config {
            mode: article_mode_config(form, thr),
            weight: Weight::WGyro(7.0),
            ..Config::default()
        };
        for i in 0..40 {
            for j in 0..40 {
                let rest = unit(
                    0.05 + 3.0 * i as f64 / 40.0,
                    std::f64::consts::TAU * j as f64 / 40.0,
                );
                let acc = unit(0.1 + 2.9 * j as f64 / 40.0, 1.0 + i as f64);
                let rates = [(i as f64 - 20.0) * 0.7, (j as f64 - 17.0) * 0.9];
                let mut est = cfg.build::<f64>().unwrap();
                assert!(est.set_state(rest, [0.0; 3]));
                let dts = TimeStep::from_seconds(dt).unwrap();
                let lib_g = article_mode(&est).rgyro(est.rest(), rates, coef_of(dts));
                let lit_g = literal_rgyro(rest, rates, dt, thr, form);
                assert_eq!(
                    lib_g.is_some(),
                    lit_g.is_some(),
                    "fallback differs at {rest:?}"
                );
                let gyro = [rates[1], -rates[0], 0.0]; // inverse of the right-handed map
                let out = est.update(acc.map(|c| c * 1.7), gyro, dts);
                let (_, lit_rest) = literal_step(rest, acc, rates, dt, 7.0, 0.01, form);
                if let (Some(a), Some(b)) = (lib_g, lit_g) {
                    for k in 0..3 {
                        worst = worst.max((a[k] - b[k]).abs());
                    }
                    compared += 1;
                }
                for (x, y) in out.rest.iter().zip(lit_rest) {
                    worst = worst.max((x - y).abs());
                }
            }
        }
    }
    assert!(compared > 2000, "{compared}");
    assert!(worst < 1e-12, "worst {worst}");
}

#[test]
fn fallback_when_rz_is_near_zero_or_an_angle_reaches_90_degrees() {
    let cfg = Config {
        mode: article_mode_config(Form::SinTan, 0.05),
        ..Config::default()
    };
    let dt = TimeStep::<f64>::from_seconds(0.01).unwrap();
    let k = coef_of(dt);
    let mut est = cfg.build::<f64>().unwrap();
    let rgyro =
        |est: &inclino::DynEstimator<f64>, rates| article_mode(est).rgyro(est.rest(), rates, k);
    // Rz = 0.03 < 0.05: fallback, Rgyro = Rest(n-1).
    let v = [0.0, (1.0f64 - 0.03 * 0.03).sqrt(), 0.03];
    assert!(est.set_state(v, [0.0; 3]));
    assert!(rgyro(&est, [0.0, 0.0]).is_none());
    let out = est.update(v, [0.0; 3], dt);
    assert!(out.fallback());
    // Rz comfortable, but the integrated Ayz crosses 90 degrees within the step.
    let a: f64 = 1.5;
    let v = [0.0, a.sin(), a.cos()];
    assert!(est.set_state(v, [0.0; 3]));
    assert!(rgyro(&est, [0.0, 0.0]).is_some());
    assert!(rgyro(&est, [0.0, 7.0]).is_none()); // 1.5 + 0.07 rad
    let out = est.update(v, [7.0, 0.0, 0.0], dt);
    assert!(out.fallback());
    // The same state stepped away from 90 degrees: no fallback.
    assert!(rgyro(&est, [0.0, -7.0]).is_some());
}

#[test]
fn free_fall_keeps_the_gyro_step() {
    for accel in [[0.0; 3], [f64::NAN, 0.0, 1.0], [f64::INFINITY, 0.0, 0.0]] {
        let mut est = Config::default().build::<f64>().unwrap();
        let dt = TimeStep::from_seconds(0.01).unwrap();
        est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
        let out = est.update(accel, [0.0, -1.0, 0.0], dt);
        assert!(out.accel_rejected() && !out.gyro_rejected());
        // Rest(n) = Rgyro: turned by 0.01 rad in the XZ plane.
        let turned = out.rest[0].atan2(out.rest[2]);
        assert!((turned - 0.01).abs() < 1e-12, "{turned}");
        assert!((norm(out.rest) - 1.0).abs() < 1e-15);
    }
}

#[test]
fn bad_gyro_reading_is_skipped_and_flagged() {
    let mut est = Config {
        trapezoid: true,
        ..Config::default()
    }
    .build::<f32>()
    .unwrap();
    let dt = TimeStep::from_seconds(0.01).unwrap();
    est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
    let before = est.rest();
    let out = est.update([0.0, 0.0, 1.0], [f32::NAN, 0.0, 0.0], dt);
    assert!(out.gyro_rejected() && !out.fallback() && !out.accel_rejected());
    assert_eq!(out.rest, before);
    let out = est.update([f32::NAN; 3], [0.0, f32::NEG_INFINITY, 0.0], dt);
    assert!(out.gyro_rejected() && out.accel_rejected());
    assert_eq!(out.rest, before);
    assert!(out.rest.iter().all(|c| c.is_finite()));
}

#[test]
fn saturated_fixed_point_inputs_give_a_unit_vector() {
    let mut est = Config::default().build::<I4F12>().unwrap();
    let dt = TimeStep::from_seconds(inclino_data::BROAD_DT_S).unwrap();
    est.update([I4F12::MAX, I4F12::MIN, I4F12::MAX], [I4F12::MAX; 3], dt);
    for _ in 0..100 {
        let out = est.update(
            [I4F12::MIN, I4F12::MAX, I4F12::DELTA],
            [I4F12::MIN, I4F12::MAX, I4F12::MAX],
            dt,
        );
        let n = norm(back(out.rest));
        assert!((n - 1.0).abs() < 0.01, "{n}");
    }
}

#[test]
fn nonsense_configuration_is_rejected() {
    let e = |cfg: Config| cfg.build::<I16F16>().err();
    let d = Config::default();
    assert_eq!(
        e(Config {
            weight: Weight::WGyro(-1.0),
            ..d
        }),
        Some(ConfigError::WGyro)
    );
    assert_eq!(
        e(Config {
            weight: Weight::WGyro(f64::NAN),
            ..d
        }),
        Some(ConfigError::WGyro)
    );
    assert_eq!(
        e(Config {
            weight: Weight::WGyro(f64::INFINITY),
            ..d
        }),
        Some(ConfigError::WGyro)
    );
    assert_eq!(
        e(Config {
            mode: article_mode_config(Form::SinTan, 1.0),
            ..d
        }),
        Some(ConfigError::RzThreshold)
    );
    assert_eq!(
        e(Config {
            mode: article_mode_config(Form::SinTan, -0.1),
            ..d
        }),
        Some(ConfigError::RzThreshold)
    );
    let bad_map = AxisMap {
        rate_axz: GyroChannel {
            index: 3,
            invert: false,
        },
        ..AxisMap::RIGHT_HANDED
    };
    assert_eq!(
        e(Config {
            mode: ModeConfig::Article {
                form: Form::SinTan,
                rz_threshold: 0.01,
                axis_map: bad_map,
            },
            ..d
        }),
        Some(ConfigError::AxisIndex)
    );
    assert!(e(Config {
        weight: Weight::WGyro(0.0),
        ..d
    })
    .is_none());
    for s in [0.0, -0.01, f64::NAN, f64::INFINITY, 1.5] {
        assert_eq!(
            TimeStep::<I4F12>::from_seconds(s).err(),
            Some(ConfigError::TimeStep),
            "{s}"
        );
        assert_eq!(
            TimeStep::<f64>::from_seconds(s).err(),
            Some(ConfigError::TimeStep),
            "{s}"
        );
    }
}

#[test]
fn time_step_keeps_precision_in_16_bit_formats() {
    // 1/285.714 s is 14.3 LSB of I4F12; the coefficient holds it to 1e-4.
    let dt = TimeStep::<I4F12>::from_seconds(inclino_data::BROAD_DT_S).unwrap();
    let cfg = Config {
        weight: Weight::WGyro(1e6),
        ..Config::default()
    };
    let mut est = cfg.build::<I4F12>().unwrap();
    est.update(to::<I4F12>([0.0, 0.0, 1.0]), to::<I4F12>([0.0; 3]), dt);
    // 2 rad/s about x for 0.5 s: 1 rad.
    for _ in 0..143 {
        est.update(
            to::<I4F12>([0.0, 0.0, 1.0]),
            to::<I4F12>([2.0, 0.0, 0.0]),
            dt,
        );
    }
    let r = back(est.rest());
    let turned = r[1].atan2(r[2]);
    let want = 2.0 * 143.0 / inclino_data::BROAD_RATE_HZ;
    assert!((turned - want).abs() < 0.02, "{turned} vs {want}");
}

#[test]
fn inclination_and_projection_angles() {
    let mut est = Config::default().build::<I16F16>().unwrap();
    let s = 0.5f64.sqrt();
    assert!(est.set_state(to::<I16F16>([s, 0.0, s]), [I16F16::ZERO; 3]));
    let inc = back(est.inclination());
    let want = [45f64.to_radians(), 90f64.to_radians(), 45f64.to_radians()];
    for k in 0..3 {
        assert!((inc[k] - want[k]).abs() < 1e-4, "{inc:?}");
    }
    let [axz, ayz] = est.projection_angles().map(I16F16::to_f64);
    assert!((axz - 45f64.to_radians()).abs() < 1e-4 && ayz.abs() < 1e-4);
}
