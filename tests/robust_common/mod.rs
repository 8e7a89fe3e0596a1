//! Helpers of the robustness tests and `examples/robust.rs`: recordings (BROAD's CSV files or
//! `inclino-sim` scenarios) as one trace type, a run of any estimator over a trace, and
//! BROAD's metric. BROAD is read through `inclino-data`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(dead_code)]

use inclino::{Output, Scalar, TiltFilter, TimeStep};
use std::path::Path;

#[allow(unused_imports)] // each test file uses some of them
pub use inclino_data::{BROAD_RATE_HZ, BROAD_TRIALS};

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

    /// Reads a BROAD CSV through `inclino-data` (columns and units:
    /// ../shared/data/README.md).
    pub fn load_broad(path: &Path) -> Trace {
        let rows = inclino_data::read_broad(path).unwrap();
        Trace {
            name: path.file_name().unwrap().to_string_lossy()[..2].to_string(),
            rate_hz: BROAD_RATE_HZ,
            acc_g: rows.iter().map(|r| r.acc_g()).collect(),
            gyr: rows.iter().map(|r| r.gyr_rad_s).collect(),
            up: rows.iter().map(|r| r.gt_up).collect(),
            moving: rows.iter().map(|r| r.moving).collect(),
            acc_saturated: vec![false; rows.len()],
            gyr_saturated: vec![false; rows.len()],
        }
    }

    pub fn len(&self) -> usize {
        self.acc_g.len()
    }
}

/// The five BROAD trials, or `None` when ../shared/data/broad is absent.
pub fn shared_broad() -> Option<Vec<Trace>> {
    let dir = inclino_data::find_broad_dir()?;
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
