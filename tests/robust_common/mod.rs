//! Helpers of the robustness tests and `examples/robust.rs`: recordings (BROAD's CSV files or
//! `inclino-sim` scenarios) as one trace type, a run of any estimator over a trace, and
//! BROAD's metric. (The same BROAD loader as `tests/common/mod.rs`, kept apart while that
//! module's API changes; the two can be merged.)
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(dead_code)]

use inclino::{Output, Scalar, TiltFilter, TimeStep};
use std::path::{Path, PathBuf};

/// The five BROAD trials in ../shared/data/broad (see its README).
pub const BROAD_TRIALS: [&str; 5] = [
    "01_undisturbed_slow_rotation_A.csv",
    "08_undisturbed_fast_rotation_with_breaks_A.csv",
    "24_disturbed_tapping_A.csv",
    "15_undisturbed_fast_translation_A.csv",
    "28_disturbed_stationary_magnet_A.csv",
];

/// BROAD's sample rate, Hz.
pub const BROAD_RATE_HZ: f64 = 285.714;

/// A recording: accelerometer (g), gyro (rad/s), truth up (unit, where known), moving flag.
pub struct Trace {
    pub name: String,
    pub rate_hz: f64,
    pub acc_g: Vec<[f64; 3]>,
    pub gyr: Vec<[f64; 3]>,
    pub up: Vec<Option<[f64; 3]>>,
    pub moving: Vec<bool>,
    pub acc_saturated: Vec<bool>,
    pub gyr_saturated: Vec<bool>,
}

impl Trace {
    /// A scenario of `inclino-sim`, sampled.
    pub fn from_recording(rec: &inclino_sim::Recording) -> Trace {
        Trace {
            name: rec.name.clone(),
            rate_hz: rec.rate_hz,
            acc_g: rec.acc_g.clone(),
            gyr: rec.gyr_rad_s.clone(),
            up: rec.up_truth.iter().map(|u| Some(*u)).collect(),
            moving: rec.moving.clone(),
            acc_saturated: rec.acc_saturated.clone(),
            gyr_saturated: rec.gyr_saturated.clone(),
        }
    }

    /// Reads a BROAD CSV (columns and units: ../shared/data/README.md; m/s² to g by
    /// 9.80665).
    pub fn load_broad(path: &Path) -> Trace {
        const G: f64 = 9.80665;
        let text = std::fs::read_to_string(path).unwrap();
        let mut t = Trace {
            name: path.file_name().unwrap().to_string_lossy()[..2].to_string(),
            rate_hz: BROAD_RATE_HZ,
            acc_g: vec![],
            gyr: vec![],
            up: vec![],
            moving: vec![],
            acc_saturated: vec![],
            gyr_saturated: vec![],
        };
        for line in text.lines().skip(1) {
            let c: Vec<Option<f64>> = line.split(',').map(|s| s.trim().parse().ok()).collect();
            let n = |k: usize| c[k].unwrap();
            t.acc_g.push([n(1) / G, n(2) / G, n(3) / G]);
            t.gyr.push([n(4), n(5), n(6)]);
            t.up.push(match (c[11], c[12], c[13]) {
                (Some(x), Some(y), Some(z)) => Some([x, y, z]),
                _ => None,
            });
            t.moving.push(n(14) != 0.0);
            t.acc_saturated.push(false);
            t.gyr_saturated.push(false);
        }
        t
    }

    pub fn len(&self) -> usize {
        self.acc_g.len()
    }
}

/// ../shared/data/broad beside the crate.
pub fn broad_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/broad")
}

/// The five BROAD trials, or `None` when ../shared/data/broad is absent.
pub fn shared_broad() -> Option<Vec<Trace>> {
    let dir = broad_dir();
    if !dir.join(BROAD_TRIALS[0]).exists() {
        return None;
    }
    Some(
        BROAD_TRIALS
            .iter()
            .map(|n| Trace::load_broad(&dir.join(n)))
            .collect(),
    )
}

/// Every output of a run of `est` over `trace`, with the estimate as f64.
pub fn run<T: Scalar, E: TiltFilter<T>>(mut est: E, trace: &Trace) -> Vec<(Output<T>, [f64; 3])> {
    let dt = TimeStep::<T>::from_seconds(1.0 / trace.rate_hz).unwrap();
    (0..trace.len())
        .map(|k| {
            let out = est.update(
                trace.acc_g[k].map(T::from_f64),
                trace.gyr[k].map(T::from_f64),
                dt,
            );
            (out, out.rest.map(T::to_f64))
        })
        .collect()
}

/// Angle between two vectors, degrees.
pub fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    (c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
        .sqrt()
        .atan2(d)
        .to_degrees()
}

/// Inclination RMSE over the moving samples with truth, degrees (BROAD's metric).
pub fn rmse_moving<T>(trace: &Trace, outs: &[(Output<T>, [f64; 3])]) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for (k, (_, e)) in outs.iter().enumerate() {
        if let (true, Some(up)) = (trace.moving[k], trace.up[k]) {
            s += angle_deg(*e, up).powi(2);
            n += 1;
        }
    }
    (s / n.max(1) as f64).sqrt()
}

/// Largest error over the samples from `from_s` on, degrees.
pub fn max_error_after<T>(trace: &Trace, outs: &[(Output<T>, [f64; 3])], from_s: f64) -> f64 {
    let k0 = (from_s * trace.rate_hz) as usize;
    outs.iter()
        .enumerate()
        .skip(k0)
        .filter_map(|(k, (_, e))| trace.up[k].map(|u| angle_deg(*e, u)))
        .fold(0.0, f64::max)
}
