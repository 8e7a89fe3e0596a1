//! Deterministic synthetic IMU scenarios with exact truth, for testing tilt estimators.
//!
//! A [`scenarios::Scenario`] is a closed-form trajectory of the sensor (orientation, body
//! angular rate and linear acceleration, see [`trajectory`]) plus models of the two sensors
//! (gain, offset, bias, drift, white noise, full-scale range, see [`sensors`]), a sample rate,
//! a duration and a seed. [`scenarios::Scenario::generate`] samples it into a [`Recording`]:
//! per sample the accelerometer (g) and gyroscope (rad/s) readings and the exact truth, the
//! unit "up" vector in the sensor frame (what a resting, perfect accelerometer reads) and
//! whether the device moves. The same scenario and seed give the same bits on every machine:
//! the noise comes from a SplitMix64 generator inside the crate ([`rng`]) and all
//! transcendental functions from the pure-Rust `libm`.
//!
//! Conventions are the project's: the gyroscope is right-handed about the sensor axes, a
//! vector fixed in the earth frame seen from the sensor obeys `dR/dt = −ω × R`, the truth
//! quaternion maps sensor to earth (earth z up).
//!
//! Use from another crate (for example as a dev-dependency of a filter's tests):
//!
//! ```
//! for scenario in inclino_sim::scenarios::all() {
//!     let rec = scenario.generate();
//!     for k in 0..rec.len() {
//!         let (acc_g, gyr_rad_s) = (rec.acc_g[k], rec.gyr_rad_s[k]);
//!         let truth_up = rec.up_truth[k];
//!         # let _ = (acc_g, gyr_rad_s, truth_up);
//!     }
//!     # break;
//! }
//! let walking = inclino_sim::scenarios::by_name("walking");
//! assert!(walking.is_some());
//! ```
//!
//! [`Recording::write_broad_csv`] writes the BROAD benchmark's column layout (accelerometer in
//! m/s², gyroscope in rad/s, truth quaternion and up vector, moving flag), so a tool that reads
//! BROAD's CSV files reads these too; [`Recording::write_csv`] appends the extra truth columns.
//!
//! The `peers` feature builds the `peers` example, which runs Madgwick, Mahony and VQF on the
//! suite (and on BROAD files given on its command line) and prints their tilt errors.

pub mod rng;
pub mod scenarios;
pub mod sensors;
pub mod trajectory;

use std::io::{self, Write};

/// Standard gravity (m/s² per g), for the m/s² columns of the CSV layout.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The columns written by [`Recording::write_broad_csv`], BROAD's layout.
pub const BROAD_COLUMNS: [&str; 15] = [
    "t_s", "acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z", "gt_qw", "gt_qx", "gt_qy",
    "gt_qz", "gt_up_x", "gt_up_y", "gt_up_z", "moving",
];

/// The columns [`Recording::write_csv`] appends after [`BROAD_COLUMNS`].
pub const EXTRA_COLUMNS: [&str; 8] = [
    "acc_sat",
    "gyr_sat",
    "rate_x",
    "rate_y",
    "rate_z",
    "gyr_bias_x",
    "gyr_bias_y",
    "gyr_bias_z",
];

/// A sampled scenario: one entry per sample in each vector, all of the same length.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// Name of the scenario that made it.
    pub name: String,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// Time of each sample (s), `k / rate_hz`.
    pub t_s: Vec<f64>,
    /// Accelerometer reading (g), specific force: about `+up` at rest.
    pub acc_g: Vec<[f64; 3]>,
    /// Gyroscope reading (rad/s), right-handed about the sensor axes.
    pub gyr_rad_s: Vec<[f64; 3]>,
    /// Exact earth "up" in the sensor frame (unit vector).
    pub up_truth: Vec<[f64; 3]>,
    /// Exact orientation, sensor to earth, `[w, x, y, z]` (unit quaternion).
    pub quat_truth: Vec<[f64; 4]>,
    /// Exact instantaneous body rate at the sample time (rad/s).
    pub rate_truth_rad_s: Vec<[f64; 3]>,
    /// The gyroscope bias in this sample (rad/s).
    pub gyr_bias_rad_s: Vec<[f64; 3]>,
    /// Whether the device moves: true body rate above [`sensors::MOVING_RATE_RAD_S`] or
    /// true linear acceleration above [`sensors::MOVING_ACC_G`].
    pub moving: Vec<bool>,
    /// Whether an accelerometer component exceeded its range (and was clipped).
    pub acc_saturated: Vec<bool>,
    /// Whether a gyroscope component exceeded its range (and was clipped).
    pub gyr_saturated: Vec<bool>,
}

impl Recording {
    /// An empty recording named `name` at `rate_hz` (Hz), room for `n` samples.
    pub fn with_capacity(name: &str, rate_hz: f64, n: usize) -> Recording {
        Recording {
            name: name.to_string(),
            rate_hz,
            t_s: Vec::with_capacity(n),
            acc_g: Vec::with_capacity(n),
            gyr_rad_s: Vec::with_capacity(n),
            up_truth: Vec::with_capacity(n),
            quat_truth: Vec::with_capacity(n),
            rate_truth_rad_s: Vec::with_capacity(n),
            gyr_bias_rad_s: Vec::with_capacity(n),
            moving: Vec::with_capacity(n),
            acc_saturated: Vec::with_capacity(n),
            gyr_saturated: Vec::with_capacity(n),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Sample period (s).
    pub fn dt_s(&self) -> f64 {
        1.0 / self.rate_hz
    }

    fn write_rows(&self, out: &mut dyn Write, extra: bool) -> io::Result<()> {
        let mut header = BROAD_COLUMNS.join(",");
        if extra {
            header.push(',');
            header.push_str(&EXTRA_COLUMNS.join(","));
        }
        writeln!(out, "{header}")?;
        for k in 0..self.len() {
            let a = self.acc_g[k].map(|c| c * STANDARD_GRAVITY);
            let g = self.gyr_rad_s[k];
            let q = self.quat_truth[k];
            let u = self.up_truth[k];
            // `{}` prints the shortest decimal that reads back to the same f64.
            write!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                self.t_s[k],
                a[0],
                a[1],
                a[2],
                g[0],
                g[1],
                g[2],
                q[0],
                q[1],
                q[2],
                q[3],
                u[0],
                u[1],
                u[2],
                u8::from(self.moving[k])
            )?;
            if extra {
                let r = self.rate_truth_rad_s[k];
                let b = self.gyr_bias_rad_s[k];
                write!(
                    out,
                    ",{},{},{},{},{},{},{},{}",
                    u8::from(self.acc_saturated[k]),
                    u8::from(self.gyr_saturated[k]),
                    r[0],
                    r[1],
                    r[2],
                    b[0],
                    b[1],
                    b[2]
                )?;
            }
            writeln!(out)?;
        }
        Ok(())
    }

    /// Writes the recording as CSV in BROAD's layout, [`BROAD_COLUMNS`]: `t_s` (s),
    /// `acc_x..z` (m/s², g times [`STANDARD_GRAVITY`]), `gyr_x..z` (rad/s), `gt_qw..gt_qz`
    /// (truth quaternion, sensor to earth, w first), `gt_up_x..z` (truth up, unit), `moving`
    /// (1 or 0). Values are printed as the shortest decimals that read back to the same f64.
    pub fn write_broad_csv(&self, out: &mut dyn Write) -> io::Result<()> {
        self.write_rows(out, false)
    }

    /// Writes BROAD's layout followed by [`EXTRA_COLUMNS`]: `acc_sat`, `gyr_sat` (1 when a
    /// component was clipped), `rate_x..z` (true body rate, rad/s), `gyr_bias_x..z` (the
    /// gyroscope bias in the sample, rad/s).
    pub fn write_csv(&self, out: &mut dyn Write) -> io::Result<()> {
        self.write_rows(out, true)
    }
}
