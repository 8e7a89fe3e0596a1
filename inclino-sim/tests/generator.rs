//! The generator's own correctness: exact truth, determinism, saturation, noise levels.

use inclino_sim::scenarios::{self, Scenario};
use inclino_sim::sensors::{noise_rms, Accelerometer, GyroBias, Gyroscope};
use inclino_sim::trajectory::{norm, quat_exp, quat_mul, quat_normalize, up_from_quat};
use inclino_sim::Recording;

fn max_abs_diff(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

/// Rotates `r`, a vector fixed in the earth frame seen in the sensor frame, over one period
/// `dt` (s) of the constant rate `w` (rad/s): dR/dt = −ω × R, exactly (Rodrigues).
fn rotate_earth_vector(r: [f64; 3], w: [f64; 3], dt: f64) -> [f64; 3] {
    let wn = norm(w);
    if wn == 0.0 {
        return r;
    }
    let k = w.map(|c| c / wn);
    let (s, c) = (-wn * dt).sin_cos();
    let kxr = [
        k[1] * r[2] - k[2] * r[1],
        k[2] * r[0] - k[0] * r[2],
        k[0] * r[1] - k[1] * r[0],
    ];
    let kdr = k[0] * r[0] + k[1] * r[1] + k[2] * r[2];
    [0, 1, 2].map(|i| r[i] * c + kxr[i] * s + k[i] * kdr * (1.0 - c))
}

#[test]
fn at_rest_accelerometer_is_gain_times_up_plus_offset() {
    let mut sc = scenarios::acc_gain_offset();
    sc.accelerometer.noise_density_g = 0.0;
    let rec = sc.generate();
    let (gain, offset) = (sc.accelerometer.gain, sc.accelerometer.offset_g);
    let mut rest = 0;
    for k in 0..rec.len() {
        if rec.moving[k] {
            continue;
        }
        rest += 1;
        let u = rec.up_truth[k];
        let expected = [0, 1, 2].map(|i| gain[i] * u[i] + offset[i]);
        assert!(max_abs_diff(rec.acc_g[k], expected) < 1e-15, "sample {k}");
        assert!((norm(u) - 1.0).abs() < 1e-15);
    }
    // The scenario starts with 5 s at rest at 100 Hz.
    assert!(rest >= 500, "{rest} rest samples");
}

#[test]
fn specific_force_in_motion_is_rotated_acceleration_plus_up() {
    let sc = scenarios::walking().with_ideal_sensors();
    let rec = sc.generate();
    for k in (0..rec.len()).step_by(7) {
        let st = sc.trajectory.state(rec.t_s[k]);
        // f = R^T (lin_acc + g_up): rotate back to the earth frame and compare.
        let f_earth = inclino_sim::trajectory::quat_rotate(rec.quat_truth[k], rec.acc_g[k]);
        let expected = [
            st.lin_acc_earth_g[0],
            st.lin_acc_earth_g[1],
            st.lin_acc_earth_g[2] + 1.0,
        ];
        assert!(max_abs_diff(f_earth, expected) < 1e-14, "sample {k}");
    }
}

#[test]
fn integrated_gyro_reproduces_truth_up_in_every_scenario() {
    for sc in scenarios::all() {
        let rec = sc.clone().with_ideal_sensors().generate();
        let dt = rec.dt_s();
        let mut q = rec.quat_truth[0];
        let mut r = rec.up_truth[0];
        let (mut worst_q, mut worst_r) = (0.0_f64, 0.0_f64);
        for k in 1..rec.len() {
            let w = rec.gyr_rad_s[k];
            // Quaternion form: q_k = q_{k-1} ⊗ exp(ω T).
            q = quat_normalize(quat_mul(q, quat_exp(w.map(|c| c * dt))));
            // Vector form, the library's convention: dR/dt = −ω × R.
            r = rotate_earth_vector(r, w, dt);
            worst_q = worst_q.max(max_abs_diff(up_from_quat(q), rec.up_truth[k]));
            worst_r = worst_r.max(max_abs_diff(r, rec.up_truth[k]));
        }
        assert!(worst_q < 1e-9, "{}: quaternion form {worst_q:e}", sc.name);
        assert!(worst_r < 1e-9, "{}: vector form {worst_r:e}", sc.name);
    }
}

/// The gyro sample (mean rate over the period) approaches the instantaneous rate at the middle
/// of the period as O(T²): halving T divides the largest difference by about 4.
#[test]
fn gyro_sample_is_the_body_rate_to_second_order() {
    let worst = |sc: Scenario| {
        let rec = sc.clone().with_ideal_sensors().generate();
        let dt = rec.dt_s();
        (1..rec.len())
            .map(|k| {
                let mid = sc.trajectory.state(rec.t_s[k] - dt / 2.0).rate_rad_s;
                max_abs_diff(rec.gyr_rad_s[k], mid)
            })
            .fold(0.0, f64::max)
    };
    let e50 = worst(scenarios::rate_50hz());
    let e100 = worst(scenarios::rate_100hz());
    let e1000 = worst(scenarios::rate_1000hz());
    let r = e50 / e100;
    assert!(
        (3.0..5.0).contains(&r),
        "50 Hz {e50:e}, 100 Hz {e100:e}: ratio {r}"
    );
    let r = e100 / e1000;
    assert!(
        (70.0..130.0).contains(&r),
        "100 Hz {e100:e}, 1 kHz {e1000:e}: ratio {r}"
    );
}

fn bits(rec: &Recording) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..rec.len() {
        out.push(rec.t_s[k].to_bits());
        for v in [
            rec.acc_g[k],
            rec.gyr_rad_s[k],
            rec.up_truth[k],
            rec.rate_truth_rad_s[k],
            rec.gyr_bias_rad_s[k],
        ] {
            out.extend(v.map(f64::to_bits));
        }
        out.extend(rec.quat_truth[k].map(f64::to_bits));
        out.push(u64::from(rec.moving[k]));
        out.push(u64::from(rec.acc_saturated[k]) << 1 | u64::from(rec.gyr_saturated[k]));
    }
    out
}

#[test]
fn determinism_same_seed_same_bits_other_seed_differs() {
    for sc in [scenarios::gyro_bias_drift(), scenarios::vibration_40hz()] {
        let a = bits(&sc.generate());
        let b = bits(&sc.generate());
        assert_eq!(a, b, "{}", sc.name);
        let other = sc.clone().with_seed(sc.seed + 1000).generate();
        let base = sc.generate();
        let differ = (0..base.len())
            .filter(|&k| base.acc_g[k] != other.acc_g[k] && base.gyr_rad_s[k] != other.gyr_rad_s[k])
            .count();
        // Continuous noise: every sample differs.
        assert_eq!(differ, base.len(), "{}", sc.name);
        // The truth does not depend on the seed.
        assert_eq!(base.up_truth, other.up_truth);
    }
}

/// FNV-1a over the bits of a recording.
fn fnv1a(words: &[u64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for byte in w.to_le_bytes() {
            h ^= u64::from(byte);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

/// The suite's bits are part of its definition: every number measured on it downstream
/// depends on them. This checksum changes when a scenario, a sensor model, the generator or
/// the arithmetic of a platform changes; update it only with a deliberate change of the suite.
#[test]
fn suite_checksum_is_stable() {
    let mut h = Vec::new();
    for sc in scenarios::all() {
        h.push(fnv1a(&bits(&sc.generate())));
    }
    let total = fnv1a(&h);
    assert_eq!(total, SUITE_CHECKSUM, "suite checksum {total:#018x}");
}

const SUITE_CHECKSUM: u64 = 0x6a98_f3a9_569f_2168;

#[test]
fn saturation_flag_set_exactly_when_a_component_exceeds_the_range() {
    let cases = [
        scenarios::fast_spin_saturated(),
        Scenario {
            accelerometer: Accelerometer {
                range_g: 1.2,
                ..scenarios::vibration_40hz().accelerometer
            },
            gyroscope: Gyroscope {
                range_rad_s: 1.0,
                ..scenarios::vibration_40hz().gyroscope
            },
            ..scenarios::vibration_40hz()
        },
    ];
    for sc in cases {
        let clipped = sc.generate();
        let mut free = sc.clone();
        free.accelerometer.range_g = f64::INFINITY;
        free.gyroscope.range_rad_s = f64::INFINITY;
        let free = free.generate();
        let (ra, rg) = (sc.accelerometer.range_g, sc.gyroscope.range_rad_s);
        let (mut n_acc, mut n_gyr) = (0, 0);
        for k in 0..clipped.len() {
            let over_a = free.acc_g[k].iter().any(|c| c.abs() > ra);
            let over_g = free.gyr_rad_s[k].iter().any(|c| c.abs() > rg);
            assert_eq!(clipped.acc_saturated[k], over_a, "{} acc {k}", sc.name);
            assert_eq!(clipped.gyr_saturated[k], over_g, "{} gyr {k}", sc.name);
            assert!(!free.acc_saturated[k] && !free.gyr_saturated[k]);
            assert_eq!(clipped.acc_g[k], free.acc_g[k].map(|c| c.clamp(-ra, ra)));
            assert_eq!(
                clipped.gyr_rad_s[k],
                free.gyr_rad_s[k].map(|c| c.clamp(-rg, rg))
            );
            n_acc += usize::from(over_a);
            n_gyr += usize::from(over_g);
        }
        // The cases are built to clip some samples of the gyro, and of the accelerometer in
        // the second case; a case that never clips would test nothing.
        assert!(n_gyr > 0, "{}: no gyro sample clipped", sc.name);
        if ra < 2.0 {
            assert!(n_acc > 0 && n_acc < clipped.len(), "{}: {n_acc}", sc.name);
        }
    }
}

#[test]
fn noise_levels_match_the_densities() {
    for sc in [scenarios::rate_100hz(), scenarios::rate_1000hz()] {
        let noisy = sc.generate();
        let mut quiet = sc.clone();
        quiet.accelerometer.noise_density_g = 0.0;
        quiet.gyroscope.noise_density_rad_s = 0.0;
        let quiet = quiet.generate();
        let n = noisy.len() as f64;
        let rms = |f: &dyn Fn(usize) -> [f64; 3]| {
            let s: f64 = (0..noisy.len())
                .map(|k| f(k).iter().map(|c| c * c).sum::<f64>())
                .sum();
            (s / (3.0 * n)).sqrt()
        };
        let acc = rms(&|k| [0, 1, 2].map(|i| noisy.acc_g[k][i] - quiet.acc_g[k][i]));
        let gyr = rms(&|k| [0, 1, 2].map(|i| noisy.gyr_rad_s[k][i] - quiet.gyr_rad_s[k][i]));
        let acc_expected = noise_rms(sc.accelerometer.noise_density_g, sc.rate_hz);
        let gyr_expected = noise_rms(sc.gyroscope.noise_density_rad_s, sc.rate_hz);
        // At least 18,000 draws: the RMS is within 2 % with overwhelming probability.
        assert!(
            (acc / acc_expected - 1.0).abs() < 0.02,
            "{}: acc {acc}",
            sc.name
        );
        assert!(
            (gyr / gyr_expected - 1.0).abs() < 0.02,
            "{}: gyr {gyr}",
            sc.name
        );
    }
    // The consumer levels at 100 Hz.
    let c = Accelerometer::consumer();
    assert!((noise_rms(c.noise_density_g, 100.0) - 0.003).abs() < 1e-12);
    let g = Gyroscope::consumer([0.0; 3]);
    assert!((noise_rms(g.noise_density_rad_s, 100.0) - 0.005).abs() < 1e-12);
}

#[test]
fn gyro_reads_rate_plus_bias_and_drift_is_as_described() {
    let mut sc = scenarios::gyro_bias_drift();
    sc.gyroscope.noise_density_rad_s = 0.0;
    let rec = sc.generate();
    let ideal = sc.clone().with_ideal_sensors().generate();
    for k in 0..rec.len() {
        let expected = [0, 1, 2].map(|i| ideal.gyr_rad_s[k][i] + rec.gyr_bias_rad_s[k][i]);
        assert!(max_abs_diff(rec.gyr_rad_s[k], expected) < 1e-15);
    }
    // Deterministic part: from (0.02, -0.02, 0.01) to (0.04, 0.0, -0.01) rad/s over 120 s.
    let b = &sc.gyroscope.bias;
    assert!(max_abs_diff(b.deterministic(0.0), [0.02, -0.02, 0.01]) < 1e-15);
    assert!(max_abs_diff(b.deterministic(120.0), [0.04, 0.0, -0.01]) < 1e-15);
    // The random walk starts at zero and wanders.
    let walk0 = max_abs_diff(rec.gyr_bias_rad_s[0], b.deterministic(0.0));
    assert_eq!(walk0, 0.0);
    let last = rec.len() - 1;
    let walk_end = max_abs_diff(rec.gyr_bias_rad_s[last], b.deterministic(rec.t_s[last]));
    assert!(walk_end > 0.0);
}

#[test]
fn random_walk_spreads_as_sqrt_time() {
    // Many seeds of a walk alone: the variance after t seconds is intensity² · t.
    let base = Scenario {
        gyroscope: Gyroscope {
            bias: GyroBias {
                random_walk_rad_s_per_sqrt_s: 0.01,
                ..GyroBias::zero()
            },
            noise_density_rad_s: 0.0,
            range_rad_s: f64::INFINITY,
        },
        duration_s: 4.0,
        rate_hz: 50.0,
        ..scenarios::still_then_moving()
    };
    let seeds = 2000;
    let mut s2 = 0.0;
    for seed in 0..seeds {
        let rec = base.clone().with_seed(seed).generate();
        let b = rec.gyr_bias_rad_s[rec.len() - 1];
        s2 += b.iter().map(|c| c * c).sum::<f64>();
    }
    let var = s2 / (3.0 * seeds as f64);
    let expected = 0.01 * 0.01 * 4.0;
    // 6000 squared Gaussians: relative standard error sqrt(2/6000) = 1.8 %.
    assert!(
        (var / expected - 1.0).abs() < 0.08,
        "variance {var:e}, expected {expected:e}"
    );
}

#[test]
fn moving_flag_follows_the_onset() {
    let rec = scenarios::still_then_moving().generate();
    for k in 0..rec.len() {
        let t = rec.t_s[k];
        if t <= 15.0 {
            assert!(!rec.moving[k], "t = {t}");
        } else if t >= 16.0 {
            assert!(rec.moving[k], "t = {t}");
        }
    }
    let rec = scenarios::moving_start().generate();
    assert!(rec.moving.iter().all(|&m| m));
}

#[test]
fn suite_is_well_formed() {
    let all = scenarios::all();
    for (i, sc) in all.iter().enumerate() {
        assert!(
            all[..i].iter().all(|o| o.name != sc.name),
            "duplicate {}",
            sc.name
        );
        assert!((30.0..=120.0).contains(&sc.duration_s), "{}", sc.name);
        let rec = sc.generate();
        assert_eq!(rec.len(), (sc.duration_s * sc.rate_hz).floor() as usize + 1);
        assert_eq!(rec.name, sc.name);
        assert!(rec
            .acc_g
            .iter()
            .chain(&rec.gyr_rad_s)
            .flatten()
            .all(|c| c.is_finite()));
        assert_eq!(scenarios::by_name(sc.name).as_ref(), Some(sc));
        // Only the scenario built to clip does.
        let clipped = rec.gyr_saturated.iter().any(|&s| s) || rec.acc_saturated.iter().any(|&s| s);
        assert_eq!(clipped, sc.name == "fast_spin_saturated", "{}", sc.name);
    }
    assert!(scenarios::by_name("no such scenario").is_none());
    // Spin rate as described: 12 rad/s plus the precession and nodding.
    let spin = scenarios::fast_spin().generate();
    let peak = spin
        .rate_truth_rad_s
        .iter()
        .map(|&w| norm(w))
        .fold(0.0, f64::max);
    assert!(peak > 12.0 && peak < 12.6, "{peak}");
}

#[test]
fn csv_round_trips_in_broad_layout() {
    let rec = scenarios::fast_spin_saturated().generate();
    let mut buf = Vec::new();
    rec.write_broad_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), inclino_sim::BROAD_COLUMNS.join(","));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), rec.len());
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 15);
        assert_eq!(row[0], rec.t_s[k]);
        for i in 0..3 {
            assert_eq!(row[1 + i], rec.acc_g[k][i] * inclino_sim::STANDARD_GRAVITY);
            assert_eq!(row[4 + i], rec.gyr_rad_s[k][i]);
            assert_eq!(row[11 + i], rec.up_truth[k][i]);
        }
        for i in 0..4 {
            assert_eq!(row[7 + i], rec.quat_truth[k][i]);
        }
        assert_eq!(row[14], f64::from(u8::from(rec.moving[k])));
    }

    let mut buf = Vec::new();
    rec.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with(&inclino_sim::BROAD_COLUMNS.join(",")));
    assert!(header.ends_with(&inclino_sim::EXTRA_COLUMNS.join(",")));
    let first: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(first.len(), 23);
    assert_eq!(first[16], "1", "the first spin sample clips the gyro");
    assert_eq!(
        first[18].parse::<f64>().unwrap(),
        rec.rate_truth_rad_s[0][1]
    );
}
