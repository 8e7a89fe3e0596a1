//! The error metric on hand-computed cases.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use inclino_study::metrics::{angle_deg, RunStats, Stat};

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b} (tol {tol})");
}

#[test]
fn angle_of_hand_computed_pairs() {
    close(angle_deg([0.0, 0.0, 1.0], [0.0, 0.0, 1.0]), 0.0, 0.0);
    close(angle_deg([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), 90.0, 1e-12);
    close(angle_deg([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]), 180.0, 1e-12);
    // (1,0,0) and (1,1,0): 45°; lengths do not matter.
    close(angle_deg([2.0, 0.0, 0.0], [1.0, 1.0, 0.0]), 45.0, 1e-12);
    // (1,1,1) against z: acos(1/√3) = 54.7356103172°.
    close(
        angle_deg([1.0, 1.0, 1.0], [0.0, 0.0, 5.0]),
        54.735_610_317_245_35,
        1e-10,
    );
    // 30° in the xz plane: (sin 30°, 0, cos 30°) = (0.5, 0, √3/2).
    close(
        angle_deg([0.5, 0.0, 3f64.sqrt() / 2.0], [0.0, 0.0, 1.0]),
        30.0,
        1e-12,
    );
    // A tiny angle, where acos(dot) would lose it: 1e-9 rad.
    let t = 1e-9f64;
    close(
        angle_deg([t.sin(), 0.0, t.cos()], [0.0, 0.0, 1.0]),
        t.to_degrees(),
        1e-18,
    );
    // Not a direction: NaN.
    assert!(angle_deg([0.0; 3], [0.0, 0.0, 1.0]).is_nan());
    assert!(angle_deg([f64::NAN, 0.0, 1.0], [0.0, 0.0, 1.0]).is_nan());
}

#[test]
fn rms_and_max_of_hand_computed_samples() {
    let mut s = Stat::default();
    assert!(s.rms().is_nan() && s.max().is_nan());
    for v in [3.0, 4.0] {
        s.push(v);
    }
    close(s.rms(), (12.5f64).sqrt(), 1e-12); // √((9 + 16) / 2)
    close(s.max(), 4.0, 0.0);
    // A non-direction counts as the worst case, 180°.
    s.push(f64::NAN);
    close(s.max(), 180.0, 0.0);
    close(
        s.rms(),
        ((9.0 + 16.0 + 180.0 * 180.0) / 3.0f64).sqrt(),
        1e-12,
    );
}

#[test]
fn pooling_merges_squares_not_rms() {
    // Recording A: errors 1, 1 (RMS 1). Recording B: error 7 (RMS 7).
    // Pooled RMS = √((1 + 1 + 49) / 3) = √17, not the mean of the RMS values (4).
    let mut a = RunStats::default();
    a.moving.push(1.0);
    a.moving.push(1.0);
    a.fallback_steps = Some(2);
    let mut b = RunStats::default();
    b.moving.push(7.0);
    b.fallback_steps = Some(3);
    a.merge(&b);
    close(a.moving.rms(), 17f64.sqrt(), 1e-12);
    close(a.moving.max(), 7.0, 0.0);
    assert_eq!(a.fallback_steps, Some(5));
}

#[test]
fn histogram_quantiles_are_bin_upper_edges() {
    use inclino_study::metrics::Hist;
    let mut h = Hist::default();
    assert!(h.quantile(0.5).is_nan());
    for _ in 0..99 {
        h.push(1.0);
    }
    h.push(100.0);
    // 1° lies in [10^0, 10^0.05): upper edge 10^0.05 = 1.1220°.
    close(h.quantile(0.5), 10f64.powf(0.05), 1e-12);
    close(h.quantile(0.99), 10f64.powf(0.05), 1e-12);
    close(h.quantile(1.0), 10f64.powf(2.05), 1e-9);
    let mut z = Hist::default();
    z.push(0.0);
    z.push(0.0);
    z.push(3.0);
    assert_eq!(z.quantile(0.5), 0.0);
    // 3° = 10^0.477 lies in [10^0.45, 10^0.5).
    close(z.quantile(1.0), 10f64.powf(0.5), 1e-12);
    z.merge(&h);
    assert_eq!(z.bins.iter().sum::<u64>(), 103);
}
