//! The modes beyond the article: the rotation update, gyro bias, acceleration
//! gating, the accelerometer low-pass and the weight as a time constant.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{angle_deg, norm};
use fixed::types::{I16F16, I4F12, I4F28};
use inclino::{
    Config, ConfigError, DynEstimator, GyroBias, LowPass, ModeConfig, Scalar, TimeStep, Weight,
};

fn rot() -> Config {
    Config {
        mode: ModeConfig::Rotation,
        weight: Weight::WGyro(1e9),
        ..Config::default()
    }
}

/// Up seen from a sensor turning at `w` (rad/s, constant) for `t` seconds,
/// starting level: Rodrigues' formula for the rotation by −w·t.
fn up_after(w: [f64; 3], t: f64) -> [f64; 3] {
    let th = norm(w) * t;
    if th == 0.0 {
        return [0.0, 0.0, 1.0];
    }
    let k = w.map(|c| c / norm(w));
    let v = [0.0, 0.0, 1.0];
    // rotate v by -th about k
    let (s, c) = (-th).sin_cos();
    let kxv = [
        k[1] * v[2] - k[2] * v[1],
        k[2] * v[0] - k[0] * v[2],
        k[0] * v[1] - k[1] * v[0],
    ];
    let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    [0, 1, 2].map(|i| v[i] * c + kxv[i] * s + k[i] * kv * (1.0 - c))
}

fn tracks_3_axis_turn<T: Scalar>(tol_deg: f64) {
    let w = [0.7, -0.4, 1.1]; // rad/s, with yaw
    let mut est = rot().build::<T>().unwrap();
    let dt = TimeStep::from_seconds(0.005).unwrap();
    est.update([0.0, 0.0, 1.0].map(T::from_f64), [T::ZERO; 3], dt);
    let mut worst: f64 = 0.0;
    for n in 1..=400 {
        let out = est.update([0.0, 0.0, 1.0].map(T::from_f64), w.map(T::from_f64), dt);
        worst = worst.max(angle_deg(
            out.rest.map(T::to_f64),
            up_after(w, 0.005 * n as f64),
        ));
    }
    eprintln!("{}: {worst} deg", core::any::type_name::<T>());
    assert!(
        worst < tol_deg,
        "{}: {worst} deg",
        core::any::type_name::<T>()
    );
}

#[test]
fn rotation_mode_follows_a_turn_about_all_three_axes() {
    // 2 s of a 1.4 rad/s turn, gyro alone (the accelerometer is held level and
    // given no weight); the second-order update's error over 400 steps.
    tracks_3_axis_turn::<f64>(0.01);
    tracks_3_axis_turn::<f32>(0.01);
    tracks_3_axis_turn::<I4F28>(0.01);
    tracks_3_axis_turn::<I16F16>(0.02);
    tracks_3_axis_turn::<I4F12>(0.5);
}

#[test]
fn yaw_alone_does_not_tilt() {
    // A sensor tilted by 0.3 rad spins about its own z at 3 rad/s: "up" turns
    // about z in the sensor frame, keeping its angle to z.
    for cfg in [rot(), Config::rotation()] {
        let mut est = cfg.build::<I16F16>().unwrap();
        let dt = TimeStep::from_seconds(0.004).unwrap();
        let mut worst: f64 = 0.0;
        for n in 0..1000 {
            let phi = -3.0 * 0.004 * n as f64;
            let up = [
                0.3f64.sin() * phi.cos(),
                0.3f64.sin() * phi.sin(),
                0.3f64.cos(),
            ];
            let out = est.update(
                up.map(I16F16::from_f64),
                [0.0, 0.0, 3.0].map(I16F16::from_f64),
                dt,
            );
            worst = worst.max(angle_deg(out.rest.map(I16F16::to_f64), up));
        }
        assert!(worst < 0.05, "{cfg:?}: {worst} deg");
    }
}

#[test]
fn start_up_calibration_finds_a_constant_bias() {
    let bias = [0.01, -0.02, 0.005]; // rad/s
    let cfg = Config {
        gyro_bias: Some(
            GyroBias {
                online_tau_s: None,
                ..GyroBias::default()
            }
            .into(),
        ),
        ..Config::rotation()
    };
    for dt_s in [0.01, 0.001] {
        let mut est = cfg.build::<I16F16>().unwrap();
        let dt = TimeStep::from_seconds(dt_s).unwrap();
        let n = (3.0 / dt_s) as usize; // 3 s still; calibration is 1 s with tau 0.25 s
        for _ in 0..n {
            est.update(
                [0.0, 0.0, 1.0].map(I16F16::from_f64),
                bias.map(I16F16::from_f64),
                dt,
            );
        }
        let b = est.gyro_bias().map(I16F16::to_f64);
        for k in 0..3 {
            // After 4 time constants: within 2 % of the offset (e^-4), plus an LSB.
            assert!(
                (b[k] - bias[k]).abs() < 0.02 * bias[k].abs() + 3e-5,
                "{dt_s}: {b:?}"
            );
        }
    }
}

#[test]
fn online_bias_follows_a_drift_only_at_rest() {
    let mut est = Config::rotation().build::<f64>().unwrap();
    let dt = TimeStep::from_seconds(0.01).unwrap();
    for _ in 0..200 {
        est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
    }
    // Moving (1 rad/s about x, accelerometer far from 1 g): the bias must not learn it.
    for _ in 0..300 {
        est.update([0.0, 0.0, 1.5], [1.0, 0.0, 0.0], dt);
    }
    assert!(est.gyro_bias()[0].abs() < 1e-9, "{:?}", est.gyro_bias());
    // At rest with a new offset of 0.02 rad/s: learnt with tau 20 s after 0.5 s at rest.
    for _ in 0..6000 {
        est.update([0.0, 0.0, 1.0], [0.02, 0.0, 0.0], dt);
    }
    let b = est.gyro_bias()[0];
    let want = 0.02 * (1.0 - (-(60.0 - 0.5) / 20.0f64).exp());
    assert!((b - want).abs() < 0.002, "{b} vs {want}");
}

#[test]
fn acceleration_gate_ignores_samples_far_from_1_g() {
    let cfg = Config {
        accel_gate_g: Some(0.3),
        weight: Weight::WGyro(0.0),
        ..Config::default()
    };
    let mut est = cfg.build::<I4F12>().unwrap();
    let dt = TimeStep::from_seconds(0.01).unwrap();
    est.update([0.0, 0.0, 1.0].map(I4F12::from_f64), [I4F12::ZERO; 3], dt);
    // A 2 g tap sideways: gated, so even with wGyro = 0 the state holds.
    let out = est.update([2.0, 0.0, 0.5].map(I4F12::from_f64), [I4F12::ZERO; 3], dt);
    assert!(out.accel_gated() && !out.accel_rejected());
    assert_eq!(out.rest.map(I4F12::to_f64), [0.0, 0.0, 1.0]);
    // 1.2 g passes the gate: with wGyro = 0 the state jumps to it.
    let out = est.update([0.0, 1.2, 0.0].map(I4F12::from_f64), [I4F12::ZERO; 3], dt);
    assert!(!out.accel_gated());
    assert_eq!(out.rest.map(I4F12::to_f64), [0.0, 1.0, 0.0]);
}

/// The time constant gives the same response at 100 Hz and at 1 kHz: after a
/// sudden 30-degree change of the accelerometer, the estimate covers 1 − e^-1
/// of it in about τ.
#[test]
fn time_constant_holds_across_sample_rates() {
    let tau = 0.5;
    let target = [30f64.to_radians().sin(), 0.0, 30f64.to_radians().cos()];
    let mut reached = Vec::new();
    for mode in [ModeConfig::ARTICLE, ModeConfig::Rotation] {
        for hz in [100.0, 1000.0] {
            let cfg = Config {
                mode,
                weight: Weight::TimeConstant(tau),
                ..Config::default()
            };
            let mut est = cfg.build::<I16F16>().unwrap();
            let dt = TimeStep::from_seconds(1.0 / hz).unwrap();
            est.update([0.0, 0.0, 1.0].map(I16F16::from_f64), [I16F16::ZERO; 3], dt);
            let steps = (tau * hz) as usize;
            for _ in 0..steps {
                est.update(target.map(I16F16::from_f64), [I16F16::ZERO; 3], dt);
            }
            let moved = angle_deg([0.0, 0.0, 1.0], est.rest().map(I16F16::to_f64));
            reached.push(moved / 30.0);
        }
    }
    for r in &reached {
        // 1 - e^-1 = 0.632 for a first-order lag; the chord-wise average is close to it.
        assert!((r - 0.632).abs() < 0.03, "{reached:?}");
    }
}

#[test]
fn low_pass_in_the_turned_frame_rejects_linear_acceleration() {
    // Level sensor shaken sideways at 2 Hz with 0.5 g: the raw accelerometer
    // swings by ±27 degrees, the low-passed vote by much less.
    let dt_s = inclino_data::BROAD_DT_S;
    let run = |lpf: Option<LowPass>| {
        let cfg = Config {
            accel_lpf: lpf,
            weight: Weight::TimeConstant(0.2),
            ..Config::rotation()
        };
        let mut est = cfg.build::<I16F16>().unwrap();
        let dt = TimeStep::from_seconds(dt_s).unwrap();
        let mut worst: f64 = 0.0;
        for n in 0..2000 {
            let a = 0.5 * (2.0 * std::f64::consts::PI * 2.0 * n as f64 * dt_s).sin();
            let out = est.update([a, 0.0, 1.0].map(I16F16::from_f64), [I16F16::ZERO; 3], dt);
            if n > 600 {
                worst = worst.max(angle_deg(out.rest.map(I16F16::to_f64), [0.0, 0.0, 1.0]));
            }
        }
        worst
    };
    let raw = run(None);
    for lpf in [LowPass::FirstOrder(1.0), LowPass::SecondOrder(1.0)] {
        let filtered = run(Some(lpf));
        assert!(
            filtered < raw / 4.0,
            "raw {raw} deg, {lpf:?} {filtered} deg"
        );
    }
}

#[test]
fn bad_settings_of_the_new_modes_are_rejected() {
    let e = |cfg: Config| cfg.build::<f32>().err();
    let r = Config::rotation();
    assert_eq!(
        e(Config {
            weight: Weight::TimeConstant(0.0),
            ..r
        }),
        Some(ConfigError::TimeConstant)
    );
    assert_eq!(
        e(Config {
            weight: Weight::TimeConstant(f64::NAN),
            ..r
        }),
        Some(ConfigError::TimeConstant)
    );
    assert_eq!(
        e(Config {
            accel_lpf: Some(LowPass::FirstOrder(-1.0)),
            ..r
        }),
        Some(ConfigError::TimeConstant)
    );
    assert_eq!(
        e(Config {
            accel_gate_g: Some(0.0),
            ..r
        }),
        Some(ConfigError::AccelGate)
    );
    let b = GyroBias::default();
    for bad in [
        GyroBias {
            startup_s: -1.0,
            ..b
        },
        GyroBias {
            online_tau_s: Some(0.0),
            ..b
        },
        GyroBias {
            still_rate_rad_s: 0.0,
            ..b
        },
        GyroBias {
            still_accel_g: f64::INFINITY,
            ..b
        },
        GyroBias {
            still_time_s: f64::NAN,
            ..b
        },
    ] {
        assert_eq!(
            e(Config {
                gyro_bias: Some(bad.into()),
                ..r
            }),
            Some(ConfigError::GyroBias),
            "{bad:?}"
        );
    }
}

#[test]
fn rotation_mode_free_fall_and_bad_gyro() {
    let mut est = Config::rotation().build::<I4F12>().unwrap();
    let dt = TimeStep::from_seconds(0.01).unwrap();
    est.update([0.0, 0.0, 1.0].map(I4F12::from_f64), [I4F12::ZERO; 3], dt);
    // Free fall: gyro step only.
    for _ in 0..50 {
        let out = est.update([I4F12::ZERO; 3], [1.0, 0.0, 0.0].map(I4F12::from_f64), dt);
        assert!(out.accel_rejected() && (norm(out.rest.map(I4F12::to_f64)) - 1.0).abs() < 1e-3);
    }
    let r = est.rest().map(I4F12::to_f64);
    assert!((r[1].atan2(r[2]) - 0.5).abs() < 0.01, "{r:?}");
}

#[test]
fn rotation_mode_cross_product_cannot_saturate_in_a_8_format() {
    // Found by the property tests: |R × ω| reached 8.03 with every rate inside
    // I4F28's ±8 and saturated, turning the estimate by 1.6e-3 degrees too
    // little in one step. The turn is now formed from R × ω/2.
    use fixed::types::I4F28;
    let cfg = Config {
        mode: ModeConfig::Rotation,
        weight: Weight::TimeConstant(0.05),
        ..Config::default()
    };
    let rest = [-0.06752827892205769, 0.6320598332784592, 0.7719716955315339];
    let gyro = [0.0, 5.708482339877795, -5.7290308551033196];
    let step = |est: &mut DynEstimator<I4F28>| {
        let dt = TimeStep::from_seconds(0.001).unwrap();
        est.update(
            [0.0, 0.0, 0.5].map(I4F28::from_f64),
            gyro.map(I4F28::from_f64),
            dt,
        )
        .rest
        .map(I4F28::to_f64)
    };
    let mut q = cfg.build::<I4F28>().unwrap();
    q.set_state(rest.map(I4F28::from_f64), [I4F28::ZERO; 3]);
    let mut f = cfg.build::<f64>().unwrap();
    f.set_state(rest.map(I4F28::from_f64).map(I4F28::to_f64), [0.0; 3]);
    let dt = TimeStep::from_seconds(0.001).unwrap();
    let want = f
        .update(
            [0.0, 0.0, 0.5],
            gyro.map(I4F28::from_f64).map(I4F28::to_f64),
            dt,
        )
        .rest;
    let got = step(&mut q);
    assert!(angle_deg(got, want) < 1e-5, "{got:?} vs {want:?}");
}

/// The rotation mode with the weight `τ = tau` s and the low-pass `lpf`, no other stage.
fn with_lowpass(tau: f64, lpf: LowPass) -> Config {
    Config {
        mode: ModeConfig::Rotation,
        weight: Weight::TimeConstant(tau),
        accel_lpf: Some(lpf),
        ..Config::default()
    }
}

/// The angle from level, rad, after 60 s at 100 Hz of a still, level sensor whose gyro reads
/// a bias of `eps` rad/s about x that no stage corrects.
fn drift_lag<T: Scalar>(cfg: &Config, eps: f64) -> f64 {
    let mut est = cfg.build::<T>().unwrap();
    let dt = TimeStep::from_hz(100).unwrap();
    let up = [0.0, 0.0, 1.0].map(T::from_f64);
    let gyro = [eps, 0.0, 0.0].map(T::from_f64);
    for _ in 0..6000 {
        est.update(up, gyro, dt);
    }
    angle_deg(est.rest().map(T::to_f64), [0.0, 0.0, 1.0]).to_radians()
}

#[test]
fn second_order_low_pass_follows_a_steady_drift_with_a_shorter_lag() {
    // With the weight τ and a low-pass τ_l, a steady drift ε (small angles) leaves the
    // estimate ε·τ_l behind with the second-order low-pass and ε·(τ + τ_l) behind with the
    // first-order one (AccelLowPass2's documentation).
    let (tau, tl, eps) = (2.0, 1.5, 0.01);
    for (lpf, predicted) in [
        (LowPass::SecondOrder(tl), eps * tl),
        (LowPass::FirstOrder(tl), eps * (tau + tl)),
    ] {
        let cfg = with_lowpass(tau, lpf);
        for (name, lag) in [
            ("f64", drift_lag::<f64>(&cfg, eps)),
            ("I16F16", drift_lag::<I16F16>(&cfg, eps)),
        ] {
            assert!(
                (lag / predicted - 1.0).abs() < 0.02,
                "{lpf:?} {name}: lag {lag:.5} rad, predicted {predicted:.5}"
            );
        }
    }
}

/// The largest angle from level, degrees, and when it happens, s, after the accelerometer
/// tilts by `step_deg` about x from a level start (100 Hz, 30 s, gyro zero).
fn step_peak<T: Scalar>(cfg: &Config, step_deg: f64) -> (f64, f64) {
    let mut est = cfg.build::<T>().unwrap();
    let dt = TimeStep::from_hz(100).unwrap();
    est.update([0.0, 0.0, 1.0].map(T::from_f64), [T::ZERO; 3], dt);
    let (s, c) = step_deg.to_radians().sin_cos();
    let tilted = [0.0, s, c].map(T::from_f64);
    let (mut peak, mut at) = (0.0f64, 0.0);
    for n in 1..=3000 {
        let out = est.update(tilted, [T::ZERO; 3], dt);
        let a = angle_deg(out.rest.map(T::to_f64), [0.0, 0.0, 1.0]);
        if a > peak {
            (peak, at) = (a, n as f64 / 100.0);
        }
    }
    (peak, at)
}

#[test]
fn second_order_low_pass_has_the_damping_it_documents() {
    // τ = 2 s, τ_l = 1.5 s: ζ = ½·√(τ_l/τ) = 0.433, ω₀ = 1/√(τ·τ_l) = 0.577 rad/s. A step
    // overshoots by exp(−πζ/√(1 − ζ²)) = 22.1 %, at π/(ω₀·√(1 − ζ²)) = 6.04 s; the two
    // first-order low-passes in a row do not overshoot.
    let (tau, tl) = (2.0f64, 1.5f64);
    let zeta = 0.5 * (tl / tau).sqrt();
    let w0 = 1.0 / (tau * tl).sqrt();
    let damped = (1.0 - zeta * zeta).sqrt();
    let overshoot = (-std::f64::consts::PI * zeta / damped).exp();
    let peak_s = std::f64::consts::PI / (w0 * damped);
    let second = with_lowpass(tau, LowPass::SecondOrder(tl));
    for (name, (peak, at)) in [
        ("f64", step_peak::<f64>(&second, 10.0)),
        ("I16F16", step_peak::<I16F16>(&second, 10.0)),
    ] {
        assert!(
            (peak / 10.0 - 1.0 - overshoot).abs() < 0.01,
            "{name}: peak {peak:.3} deg, predicted overshoot {overshoot:.3}"
        );
        assert!(
            (at - peak_s).abs() < 0.15,
            "{name}: peak at {at} s, predicted {peak_s:.2}"
        );
    }
    let (peak, _) = step_peak::<f64>(&with_lowpass(tau, LowPass::FirstOrder(tl)), 10.0);
    assert!(peak <= 10.0 + 1e-6, "first order: peak {peak} deg");
}
