//! The robustness stages' settings: bad values are errors, not panics; a stage that is off
//! costs no memory.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fixed::types::{I16F16, I6F10};
use inclino::presets::{self, Recommended, Tuned};
use inclino::{
    AccelRejection, BiasTracker, BiasTracking, Config, ConfigError, Estimator, RangeCheck,
    Rejection, Rotation, SensorRange, TimeStep,
};

#[test]
fn bad_settings_are_errors() {
    let t = |s: BiasTracking| BiasTracker::<f32>::new(s).err();
    let d = BiasTracking::DEFAULT;
    for s in [
        BiasTracking {
            rest_rate_rad_s: 0.0,
            ..d
        },
        BiasTracking {
            rest_filter_s: f64::NAN,
            ..d
        },
        BiasTracking {
            rest_time_s: -1.0,
            ..d
        },
        BiasTracking {
            rest_tau_s: f64::INFINITY,
            ..d
        },
        BiasTracking {
            motion_tau_s: Some(0.0),
            ..d
        },
        BiasTracking {
            motion_tau_after_rest_s: Some(-3.0),
            ..d
        },
        BiasTracking {
            max_bias_rad_s: 0.0,
            ..d
        },
        BiasTracking {
            rest_accel_g: Some(0.0),
            ..d
        },
        BiasTracking {
            start_up_s: Some(0.0),
            ..d
        },
        BiasTracking {
            start_up_s: Some(f64::NAN),
            ..d
        },
    ] {
        assert_eq!(t(s), Some(ConfigError::BiasTracking), "{s:?}");
    }
    let r = Rejection::DEFAULT;
    for s in [
        Rejection {
            max_angle_deg: 0.0,
            ..r
        },
        Rejection {
            max_angle_deg: 91.0,
            ..r
        },
        Rejection {
            max_norm_error_g: Some(f64::NAN),
            ..r
        },
        Rejection {
            recovery_s: 0.0,
            ..r
        },
    ] {
        assert_eq!(
            AccelRejection::<f32>::new(s).err(),
            Some(ConfigError::AccelGate)
        );
    }
    let g = SensorRange::DEFAULT;
    for s in [
        SensorRange {
            accel_full_scale_g: 0.0,
            ..g
        },
        SensorRange {
            gyro_full_scale_rad_s: f64::INFINITY,
            ..g
        },
    ] {
        assert_eq!(
            RangeCheck::<f32>::new(s).err(),
            Some(ConfigError::SensorRange)
        );
    }
    // Two bias stages at once cannot be written: `Config::gyro_bias` holds one
    // `BiasConfig`. A bad tracker setting is its own error.
    let bad = Config {
        gyro_bias: Some(
            inclino::stages::BiasTracking {
                rest_tau_s: -1.0,
                ..inclino::stages::BiasTracking::DEFAULT
            }
            .into(),
        ),
        ..Config::RECOMMENDED
    };
    assert_eq!(bad.build::<f32>().err(), Some(ConfigError::BiasTracking));
    // A 16-bit format holds the defaults (thresholds clamp to the type's range).
    assert!(presets::recommended::<I6F10>().is_ok());
    assert!(RangeCheck::<I6F10>::new(SensorRange::DEFAULT).is_ok());
}

/// The cos threshold of the rejection: a sample 9.9° off passes, 10.1° off is rejected (the
/// recovery clock far from its period).
#[test]
fn rejection_angle_is_the_setting() {
    for (deg, rejected) in [(9.9f64, false), (10.1, true)] {
        let gate = AccelRejection::<f64>::new(Rejection {
            max_norm_error_g: None,
            ..Rejection::DEFAULT
        })
        .unwrap();
        let mut est = Estimator::new(Rotation::new(), inclino::Weight::TimeConstant(1.0))
            .unwrap()
            .with_gate(gate);
        let dt = TimeStep::<f64>::from_hz(100).unwrap();
        est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
        let a = deg.to_radians();
        let out = est.update([a.sin(), 0.0, a.cos()], [0.0; 3], dt);
        assert_eq!(out.accel_gated(), rejected, "{deg} deg");
    }
}

/// NaN, infinite and zero readings through the recommended preset: flags, no panic, a unit
/// `Rest`.
#[test]
fn bad_readings_keep_a_unit_state() {
    let mut est = presets::recommended::<f32>().unwrap();
    let dt = TimeStep::<f32>::from_hz(100).unwrap();
    let inputs = [
        ([0.0, 0.0, 1.0], [0.0; 3]),
        ([f32::NAN, 0.0, 1.0], [0.0; 3]),
        ([0.0, 0.0, 1.0], [f32::INFINITY, 0.0, 0.0]),
        ([0.0; 3], [0.1; 3]),
        ([40.0, 0.0, 1.0], [50.0, 0.0, 0.0]),
        ([0.0, 0.0, 1.0], [0.0; 3]),
    ];
    for (a, g) in inputs {
        let o = est.update(a, g, dt);
        let n: f32 = o.rest.iter().map(|x| x * x).sum();
        assert!((n - 1.0).abs() < 1e-5, "{o:?}");
    }
    let o = est.update([40.0, 0.0, 1.0], [50.0, 0.0, 0.0], dt);
    assert!(o.accel_over_range() && o.gyro_over_range() && o.accel_gated());
}

/// Stages that are off are `()`: the recommended type is larger than the tuned one only by
/// its stages' state.
#[test]
fn off_stages_cost_nothing() {
    use core::mem::size_of;
    assert_eq!(size_of::<()>(), 0);
    let plain = size_of::<Estimator<I16F16, Rotation<I16F16>>>();
    assert!(size_of::<Tuned<I16F16>>() > plain);
    assert!(
        size_of::<Recommended<I16F16>>()
            > size_of::<Estimator<I16F16, Rotation<I16F16>, (), (), RangeCheck<I16F16>>>()
    );
    assert!(
        size_of::<Estimator<I16F16, Rotation<I16F16>, (), (), RangeCheck<I16F16>>>()
            <= plain + size_of::<RangeCheck<I16F16>>()
    );
}
