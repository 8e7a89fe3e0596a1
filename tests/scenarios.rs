//! The recommended preset on the synthetic scenario suite of `inclino-sim` (exact truth), in
//! f64 and in I16F16, and the output flags of the robustness stages.
//!
//! Every bound is the value measured by `cargo run --release --example robust` (the same run
//! as here: the generator and the estimator are deterministic) with a stated margin: 5 % of
//! the value, at least 0.02 degrees, so that a change of the estimator that costs accuracy
//! shows, while a change of rounding does not.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(clippy::needless_range_loop)] // parallel arrays of a trace, indexed by sample

mod robust_common;

use fixed::types::I16F16;
use inclino::{
    presets, AccelRejection, Config, Estimator, Rejection, Rotation, Scalar, SensorRange, TimeStep,
    Weight,
};
use robust_common::{max_error_after, rmse_moving, run, shared_broad, Trace};

/// `(scenario, measured RMSE f64, measured RMSE I16F16)`, degrees, recommended preset.
const MEASURED: [(&str, f64, f64); 11] = [
    ("still_then_moving", 0.399, 0.399),
    ("moving_start", 2.203, 2.203),
    ("acc_gain_offset", 3.830, 3.830),
    ("gyro_bias_drift", 1.659, 1.659),
    ("vibration_40hz", 0.401, 0.401),
    ("fast_spin", 0.517, 0.517),
    ("rate_50hz", 0.429, 0.429),
    ("rate_100hz", 0.409, 0.409),
    ("rate_285hz", 0.433, 0.433),
    ("rate_1000hz", 0.496, 0.496),
    ("walking", 0.209, 0.209),
];

/// The measured value plus the margin of the module doc.
fn bound(measured: f64) -> f64 {
    measured + (0.05 * measured).max(0.02)
}

fn trace(name: &str) -> Trace {
    Trace::from_recording(&inclino_sim::scenarios::by_name(name).unwrap().generate())
}

fn check<T: Scalar>(name: &str, measured: f64) {
    let t = trace(name);
    let e = rmse_moving(&t, &run::<T, _>(presets::recommended::<T>().unwrap(), &t));
    assert!(
        e <= bound(measured),
        "{name}: {e:.3} deg > {:.3} (measured {measured})",
        bound(measured)
    );
    // And the typed preset is the run-time one, bit for bit.
    let d = run::<T, _>(Config::RECOMMENDED.build::<T>().unwrap(), &t);
    let s = run::<T, _>(presets::recommended::<T>().unwrap(), &t);
    assert!(
        d.iter().zip(&s).all(|(a, b)| a.0.rest == b.0.rest),
        "{name}"
    );
}

#[test]
fn recommended_meets_the_suite_bounds_f64() {
    for (name, m, _) in MEASURED {
        check::<f64>(name, m);
    }
}

#[test]
fn recommended_meets_the_suite_bounds_i16f16() {
    for (name, _, m) in MEASURED {
        check::<I16F16>(name, m);
    }
}

/// The suite's sensors are within range (±16 g, ±2000 deg/s): the default range check never
/// flags them.
#[test]
fn no_over_range_flag_within_range() {
    for (name, _, _) in MEASURED {
        let t = trace(name);
        assert!(t.gyr_saturated.iter().chain(&t.acc_saturated).all(|s| !s));
        let outs = run::<f64, _>(presets::recommended::<f64>().unwrap(), &t);
        assert!(
            outs.iter()
                .all(|(o, _)| !o.gyro_over_range() && !o.accel_over_range()),
            "{name}"
        );
    }
}

/// A ±500 deg/s gyro clipped by the spin: every clipped sample is flagged, in f64 and
/// I16F16, and the flag is not raised where the reading is below 99 % of the full scale.
#[test]
fn clipped_gyro_is_flagged() {
    let t = trace("fast_spin_saturated");
    let range = SensorRange {
        gyro_full_scale_rad_s: 500f64.to_radians(),
        ..SensorRange::DEFAULT
    };
    let cfg = Config {
        sensor_range: Some(range),
        ..Config::RECOMMENDED
    };
    fn flags<T: Scalar>(cfg: &Config, t: &Trace) -> Vec<bool> {
        run::<T, _>(cfg.build::<T>().unwrap(), t)
            .iter()
            .map(|(o, _)| o.gyro_over_range())
            .collect()
    }
    let lim = 0.99 * 500f64.to_radians();
    for f in [flags::<f64>(&cfg, &t), flags::<I16F16>(&cfg, &t)] {
        let mut clipped = 0;
        for k in 0..t.len() {
            let near = t.gyr[k].iter().any(|c| c.abs() >= lim - 1e-4);
            if t.gyr_saturated[k] {
                clipped += 1;
                assert!(f[k], "sample {k}: clipped, not flagged");
            } else if !near {
                assert!(!f[k], "sample {k}: flagged below 99 % of full scale");
            }
        }
        assert!(clipped > t.len() / 2, "the scenario clips most samples");
    }
}

/// Rates in deg/s fed as rad/s: the hand-held motion (peak about 1.5 rad/s, 86 deg/s) exceeds
/// ±2000 deg/s = 34.9 rad/s as a number, and the range check says so.
#[test]
fn rates_in_degrees_are_flagged() {
    let mut t = trace("still_then_moving");
    for g in &mut t.gyr {
        *g = g.map(f64::to_degrees);
    }
    let outs = run::<f64, _>(presets::recommended::<f64>().unwrap(), &t);
    let flagged = outs.iter().filter(|(o, _)| o.gyro_over_range()).count();
    // Before the motion (15 s at rest): no flag; in motion, flags.
    assert!(outs[..1400].iter().all(|(o, _)| !o.gyro_over_range()));
    assert!(flagged > 100, "{flagged} flagged samples");
}

/// The bias flag: not calibrated at the start; calibrated after the still start (1 s of rest
/// detection, then 3 s of rest updates with τ = 1 s), and the estimate then within 0.002 rad/s
/// of the truth (noise averaged over 1 s: about 0.0007 rad/s per axis).
#[test]
fn bias_flag_after_a_still_start() {
    let t = trace("still_then_moving");
    let rec = inclino_sim::scenarios::by_name("still_then_moving")
        .unwrap()
        .generate();
    let mut est = presets::recommended::<f64>().unwrap();
    let dt = TimeStep::<f64>::from_seconds(1.0 / t.rate_hz).unwrap();
    for k in 0..t.len() {
        let o = est.update(t.acc_g[k], t.gyr[k], dt);
        let s = k as f64 / t.rate_hz;
        if s < 3.9 {
            assert!(!o.bias_calibrated(), "calibrated at {s} s");
        }
        if (4.1..15.0).contains(&s) {
            assert!(o.bias_calibrated(), "not calibrated at {s} s");
            let b = est.gyro_bias();
            for i in 0..3 {
                assert!(
                    (b[i] - rec.gyr_bias_rad_s[k][i]).abs() < 0.002,
                    "{s} s: {b:?}"
                );
            }
        }
    }
}

/// Starting in motion, no rest: the flag stays down until the correction in motion, which
/// starts after the 3 s start-up phase, has run for three of its time constants (30 s), then
/// goes up.
#[test]
fn bias_flag_when_starting_in_motion() {
    let t = trace("moving_start");
    let outs = run::<f64, _>(presets::recommended::<f64>().unwrap(), &t);
    let first = outs.iter().position(|(o, _)| o.bias_calibrated()).unwrap();
    let s = first as f64 / t.rate_hz;
    assert!((32.9..34.0).contains(&s), "calibrated at {s} s");
}

/// An accelerometer reading 6 % high on every axis behind a magnitude test of 0.05 g: at rest
/// it fails the test in every sample. The magnitude gate alone leaves the rotation mode on the
/// gyro (and its uncalibrated bias) for the whole 15 s still start: measured worst error after
/// 10 s, 19.48 deg. The same test in the rejection stage, with its 5 s recovery, lets the
/// accelerometer back in: measured 6.20 deg (bound 6.51, the margin of the module doc), and
/// the recovery flag is raised.
#[test]
fn rejection_recovers_from_a_miscalibrated_accelerometer() {
    let mut sc = inclino_sim::scenarios::still_then_moving();
    sc.accelerometer.gain = [1.06; 3];
    let t = Trace::from_recording(&sc.generate());
    let rotation = || Estimator::new(Rotation::new(), Weight::TimeConstant(1.0)).unwrap();
    let gate = AccelRejection::<f64>::new(Rejection {
        max_angle_deg: 90.0,
        max_norm_error_g: Some(0.05),
        recovery_s: 5.0,
    })
    .unwrap();
    let outs = run::<f64, _>(rotation().with_gate(gate), &t);
    assert!(outs.iter().any(|(o, _)| o.accel_recovering()));
    let worst = max_error_after(&t, &outs, 10.0);
    assert!(
        worst <= bound(6.20),
        "largest error after 10 s: {worst:.2} deg"
    );
    let gated = rotation().with_gate(inclino::AccelGate::<f64>::new(0.05).unwrap());
    let worst_gated = max_error_after(&t, &run::<f64, _>(gated, &t), 10.0);
    assert!(
        worst_gated > 2.0 * worst,
        "{worst_gated:.2} deg with the gate alone"
    );
}

/// The BROAD trials (when ../shared/data/broad is there): the recommended preset within the
/// measured RMSE per trial plus the margin, f64 and I16F16.
#[test]
fn recommended_on_broad() {
    let Some(trials) = shared_broad() else {
        println!("skipped: ../shared/data/broad is not here");
        return;
    };
    // (trial, f64, I16F16), measured by examples/robust.rs.
    let measured = [
        ("01", 0.531, 0.530),
        ("08", 1.400, 1.401),
        ("24", 0.692, 0.692),
        ("15", 0.497, 0.497),
        ("28", 1.102, 1.102),
    ];
    for (t, (name, m64, m16)) in trials.iter().zip(measured) {
        assert_eq!(t.name, name);
        let e64 = rmse_moving(t, &run::<f64, _>(presets::recommended::<f64>().unwrap(), t));
        let e16 = rmse_moving(
            t,
            &run::<I16F16, _>(presets::recommended::<I16F16>().unwrap(), t),
        );
        assert!(e64 <= bound(m64), "{name} f64: {e64:.3}");
        assert!(e16 <= bound(m16), "{name} I16F16: {e16:.3}");
    }
}

/// Starting in motion (`moving_start`: 0.3 g of acceleration in the first sample): the start-up
/// phase takes the mean of the samples for 3 s and then hands a settled estimate to the
/// low-pass and the correction in motion. Without it the first sample's error goes through
/// the second-order low-pass and drives the bias correction the wrong way. Measured worst
/// error from 4 s on, f64 and I16F16: 2.959 deg with the phase (bound with the module doc's
/// margin), 8.926 without (RMSE over the recording 2.203 and 3.973 deg).
#[test]
fn start_up_phase_settles_a_moving_start() {
    let t = trace("moving_start");
    let without = Config {
        gyro_bias: Some(
            inclino::BiasTracking {
                start_up_s: None,
                ..inclino::BiasTracking::DEFAULT
            }
            .into(),
        ),
        ..Config::RECOMMENDED
    };
    let worst = |cfg: Config| {
        [
            max_error_after(&t, &run::<f64, _>(cfg.build::<f64>().unwrap(), &t), 4.0),
            max_error_after(
                &t,
                &run::<I16F16, _>(cfg.build::<I16F16>().unwrap(), &t),
                4.0,
            ),
        ]
    };
    let with = worst(Config::RECOMMENDED);
    let off = worst(without);
    for i in 0..2 {
        assert!(with[i] <= bound(2.959), "{with:?}");
        assert!(off[i] > 2.0 * with[i], "{off:?} without the phase");
    }
}
