//! The named scenario suite.
//!
//! Every scenario uses a consumer MEMS sensor pair unless its doc says otherwise: an
//! accelerometer with 0.003 g RMS white noise at 100 Hz (a density of 4.2·10⁻⁴ g/√Hz, so
//! 0.0021 g at 50 Hz and 0.0095 g at 1 kHz), unit gain, no offset, ±16 g; a gyroscope with
//! 0.005 rad/s RMS white noise at 100 Hz (7.1·10⁻⁴ rad/s/√Hz), a constant bias
//! [`CONSUMER_GYRO_BIAS`] and ±2000 °/s. Angles in the motion descriptions are about earth
//! axes, outermost first (yaw about earth z, then pitch about y, then roll about x), then a
//! fixed mounting rotation of the sensor on the moving body, so that "up" is not near a sensor
//! axis.

use core::f64::consts::PI;

use crate::sensors::{simulate, Accelerometer, GyroBias, Gyroscope};
use crate::trajectory::{quat_exp, unit, Angle, AxisRotation, Onset, Sine, Trajectory};
use crate::Recording;

/// The constant gyroscope bias of the consumer sensor (rad/s): each axis within 0.02 rad/s.
pub const CONSUMER_GYRO_BIAS: [f64; 3] = [0.012, -0.018, 0.008];

/// A named scenario: trajectory, sensors, sample rate, duration and seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Short name (lower case, underscores).
    pub name: &'static str,
    /// One line on what it exercises.
    pub summary: &'static str,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// Duration (s); the recording has `floor(duration_s · rate_hz) + 1` samples.
    pub duration_s: f64,
    /// The motion.
    pub trajectory: Trajectory,
    /// Accelerometer model.
    pub accelerometer: Accelerometer,
    /// Gyroscope model.
    pub gyroscope: Gyroscope,
    /// Seed of the noise.
    pub seed: u64,
}

impl Scenario {
    /// Samples the scenario (deterministic: the same scenario gives the same bits).
    pub fn generate(&self) -> Recording {
        simulate(
            self.name,
            &self.trajectory,
            &self.accelerometer,
            &self.gyroscope,
            self.rate_hz,
            self.duration_s,
            self.seed,
        )
    }

    /// The same scenario with another noise seed.
    pub fn with_seed(mut self, seed: u64) -> Scenario {
        self.seed = seed;
        self
    }

    /// The same motion with exact sensors: no noise, bias, gain or offset error, no range.
    pub fn with_ideal_sensors(mut self) -> Scenario {
        self.accelerometer = Accelerometer::ideal();
        self.gyroscope = Gyroscope::ideal();
        self
    }
}

fn rot(axis: [f64; 3], offset_rad: f64, rate_rad_s: f64, sines: Vec<Sine>) -> AxisRotation {
    AxisRotation {
        axis,
        angle: Angle {
            offset_rad,
            rate_rad_s,
            sines,
        },
    }
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];

/// The common motion of several scenarios, like a hand-held device being looked at and
/// turned: yaw 0.2 rad/s plus ±0.8 rad at 0.05 Hz; pitch ±0.5 rad at 0.21 Hz and ±0.2 rad
/// at 0.67 Hz about −0.1 rad; roll ±0.6 rad at 0.17 Hz and ±0.15 rad at 0.9 Hz about
/// 0.15 rad (peak rates about 1.5 rad/s per axis); earth-frame linear acceleration ±0.15 g at
/// 0.4 Hz and ±0.05 g at 1.3 Hz on x, ±0.12 g at 0.55 Hz on y, ±0.1 g at 0.7 Hz on z.
/// Mounted with a rotation vector (0.2, −0.3, 0.1) rad.
fn common_motion(onset: Option<Onset>) -> Trajectory {
    Trajectory {
        rotations: vec![
            rot(Z, 0.4, 0.2, vec![Sine::new(0.8, 0.05, 0.0)]),
            rot(
                Y,
                -0.1,
                0.0,
                vec![Sine::new(0.5, 0.21, 0.3), Sine::new(0.2, 0.67, 1.1)],
            ),
            rot(
                X,
                0.15,
                0.0,
                vec![Sine::new(0.6, 0.17, 2.0), Sine::new(0.15, 0.9, 0.4)],
            ),
        ],
        mount: quat_exp([0.2, -0.3, 0.1]),
        acc_earth: [
            vec![Sine::new(0.15, 0.4, 0.0), Sine::new(0.05, 1.3, 0.7)],
            vec![Sine::new(0.12, 0.55, 1.0)],
            vec![Sine::new(0.1, 0.7, 2.0)],
        ],
        acc_sensor: [vec![], vec![], vec![]],
        onset,
    }
}

fn consumer_gyro() -> Gyroscope {
    Gyroscope::consumer(CONSUMER_GYRO_BIAS)
}

/// Baseline, 100 Hz, 60 s: 15 s at rest (tilted by the offsets of the common motion, about
/// 0.4 rad from level with the mount), then the common motion, ramped in over 1 s. Consumer
/// sensors.
pub fn still_then_moving() -> Scenario {
    Scenario {
        name: "still_then_moving",
        summary: "15 s at rest, then hand-held motion (baseline)",
        rate_hz: 100.0,
        duration_s: 60.0,
        trajectory: common_motion(Some(Onset {
            start_s: 15.0,
            ramp_s: 1.0,
        })),
        accelerometer: Accelerometer::consumer(),
        gyroscope: consumer_gyro(),
        seed: 1,
    }
}

/// No still start, 100 Hz, 60 s: the device is already moving at `t = 0`, at about 0.6 rad
/// from level (pitch 0.35 rad, roll 0.5 rad before the mount), turning at about 1 rad/s, and
/// accelerating at 0.3 g (earth x, 0.5 Hz, at its peak at `t = 0`) on top of the common
/// translation: a filter that starts from the first accelerometer sample starts wrong.
/// Consumer sensors.
pub fn moving_start() -> Scenario {
    let mut traj = common_motion(None);
    traj.rotations[1] = rot(
        Y,
        0.35,
        0.0,
        vec![Sine::new(0.5, 0.21, 0.0), Sine::new(0.2, 0.67, 0.0)],
    );
    traj.rotations[2] = rot(
        X,
        0.5,
        0.0,
        vec![Sine::new(0.6, 0.17, 0.0), Sine::new(0.15, 0.9, 0.0)],
    );
    traj.acc_earth[0].push(Sine::new(0.3, 0.5, PI / 2.0));
    Scenario {
        name: "moving_start",
        summary: "already moving and accelerating at t = 0",
        rate_hz: 100.0,
        duration_s: 60.0,
        trajectory: traj,
        accelerometer: Accelerometer::consumer(),
        gyroscope: consumer_gyro(),
        seed: 2,
    }
}

/// Accelerometer errors, 100 Hz, 60 s: 5 s at rest then the common motion, read by an
/// accelerometer with 6 % gain error on x (gain 1.06, 1, 1) and offsets (0.05, −0.03,
/// 0.04) g; otherwise consumer sensors. At rest the reading is `gain ⊙ up + offset`, which
/// is neither unit length nor along up.
pub fn acc_gain_offset() -> Scenario {
    Scenario {
        name: "acc_gain_offset",
        summary: "accelerometer gain 1.06 on x, offsets (0.05, -0.03, 0.04) g",
        rate_hz: 100.0,
        duration_s: 60.0,
        trajectory: common_motion(Some(Onset {
            start_s: 5.0,
            ramp_s: 1.0,
        })),
        accelerometer: Accelerometer {
            gain: [1.06, 1.0, 1.0],
            offset_g: [0.05, -0.03, 0.04],
            ..Accelerometer::consumer()
        },
        gyroscope: consumer_gyro(),
        seed: 3,
    }
}

/// Gyroscope bias drifting over minutes, 100 Hz, 120 s: 5 s at rest then the common motion;
/// the gyroscope bias moves smoothly (half a cosine) from (0.02, −0.02, 0.01) rad/s at
/// `t = 0` by (0.02, 0.02, −0.02) rad/s over the 120 s, plus a random walk of
/// 2·10⁻⁴ rad/s/√s (about 0.002 rad/s after 2 min). Consumer noise.
pub fn gyro_bias_drift() -> Scenario {
    let mut bias = GyroBias::drifting([0.02, -0.02, 0.01], [0.02, 0.02, -0.02], 120.0);
    bias.random_walk_rad_s_per_sqrt_s = 2e-4;
    Scenario {
        name: "gyro_bias_drift",
        summary: "gyro bias drifting by 0.02 rad/s per axis over 2 min, plus a random walk",
        rate_hz: 100.0,
        duration_s: 120.0,
        trajectory: common_motion(Some(Onset {
            start_s: 5.0,
            ramp_s: 1.0,
        })),
        accelerometer: Accelerometer::consumer(),
        gyroscope: Gyroscope {
            bias,
            ..consumer_gyro()
        },
        seed: 4,
    }
}

/// Vibration well above the motion, 200 Hz, 60 s: 5 s at rest, then, ramped in over 1 s
/// together, the common motion and a vibrating mount: linear acceleration fixed to the sensor
/// axes of 0.5 g at 40 Hz along the sensor direction (0.3, 0.2, 0.93) (normalised) and 0.1 g
/// at 43.7 Hz along sensor x, and an angular vibration of ±0.001 rad at 40 Hz about sensor x
/// (±0.25 rad/s on the gyro). Consumer sensors with a ±8 g accelerometer.
pub fn vibration_40hz() -> Scenario {
    let mut traj = common_motion(Some(Onset {
        start_s: 5.0,
        ramp_s: 1.0,
    }));
    let d = unit([0.3, 0.2, 0.93]);
    for (k, dk) in d.iter().enumerate() {
        traj.acc_sensor[k].push(Sine::new(0.5 * dk, 40.0, 0.0));
    }
    traj.acc_sensor[0].push(Sine::new(0.1, 43.7, 1.0));
    // Innermost rotation: about the body's x axis just before the mount.
    traj.rotations
        .push(rot(X, 0.0, 0.0, vec![Sine::new(0.001, 40.0, 0.5)]));
    Scenario {
        name: "vibration_40hz",
        summary: "0.5 g at 40 Hz (and 0.1 g at 43.7 Hz) on top of the hand-held motion",
        rate_hz: 200.0,
        duration_s: 60.0,
        trajectory: traj,
        accelerometer: Accelerometer {
            range_g: 8.0,
            ..Accelerometer::consumer()
        },
        gyroscope: consumer_gyro(),
        seed: 5,
    }
}

fn spin_trajectory() -> Trajectory {
    Trajectory {
        rotations: vec![
            // Slow precession of the tilted spin axis about earth z.
            rot(Z, 0.0, 0.3, vec![]),
            // The spin axis tilted 30° from vertical, nodding ±8° at 0.15 Hz.
            rot(
                X,
                30f64.to_radians(),
                0.0,
                vec![Sine::new(8f64.to_radians(), 0.15, 0.0)],
            ),
            // The spin itself.
            rot(Z, 0.0, 12.0, vec![]),
        ],
        // The sensor mounted about 25° off the spin axis.
        mount: quat_exp([0.35, -0.25, 0.0]),
        acc_earth: [vec![], vec![], vec![]],
        acc_sensor: [vec![], vec![], vec![]],
        onset: None,
    }
}

/// Fast spin, 200 Hz, 40 s: the sensor spins at 12 rad/s about a body axis about 25° off its
/// own z axis; the spin axis is tilted 30° (±8° at 0.15 Hz) from vertical and precesses about
/// vertical at 0.3 rad/s. No translation (the sensor sits on the spin axis). Spinning from
/// `t = 0`. Consumer sensors (±2000 °/s: no saturation).
pub fn fast_spin() -> Scenario {
    Scenario {
        name: "fast_spin",
        summary: "12 rad/s spin about a tilted, precessing axis",
        rate_hz: 200.0,
        duration_s: 40.0,
        trajectory: spin_trajectory(),
        accelerometer: Accelerometer::consumer(),
        gyroscope: consumer_gyro(),
        seed: 6,
    }
}

/// [`fast_spin`] read by a gyroscope with a ±500 °/s (8.73 rad/s) range: the spin component
/// on sensor z (about 10.9 rad/s) is clipped in every sample.
pub fn fast_spin_saturated() -> Scenario {
    Scenario {
        name: "fast_spin_saturated",
        summary: "fast_spin with a +-500 deg/s gyro: clipped throughout",
        gyroscope: Gyroscope {
            range_rad_s: 500f64.to_radians(),
            ..consumer_gyro()
        },
        seed: 7,
        ..fast_spin()
    }
}

fn at_rate(name: &'static str, summary: &'static str, rate_hz: f64) -> Scenario {
    Scenario {
        name,
        summary,
        rate_hz,
        duration_s: 60.0,
        trajectory: common_motion(Some(Onset {
            start_s: 3.0,
            ramp_s: 1.0,
        })),
        accelerometer: Accelerometer::consumer(),
        gyroscope: consumer_gyro(),
        seed: 8,
    }
}

/// The common motion after 3 s at rest, 60 s, sampled at 50 Hz (consumer sensors: the same
/// noise densities, so per-sample noise scales with the square root of the rate).
pub fn rate_50hz() -> Scenario {
    at_rate("rate_50hz", "common motion at 50 Hz", 50.0)
}

/// [`rate_50hz`]'s motion and sensors at 100 Hz.
pub fn rate_100hz() -> Scenario {
    at_rate("rate_100hz", "common motion at 100 Hz", 100.0)
}

/// [`rate_50hz`]'s motion and sensors at 285.714 Hz (BROAD's rate).
pub fn rate_285hz() -> Scenario {
    at_rate("rate_285hz", "common motion at 285.714 Hz", 285.714)
}

/// [`rate_50hz`]'s motion and sensors at 1 kHz.
pub fn rate_1000hz() -> Scenario {
    at_rate("rate_1000hz", "common motion at 1 kHz", 1000.0)
}

/// Walking with a head-worn sensor, 100 Hz, 90 s: 3 s standing still, then walking ramped
/// in over 1.5 s. Steps at 1.8 Hz: earth-vertical acceleration ±0.3 g at 1.8 Hz plus ±0.06 g
/// at 3.6 Hz, forward (earth x) ±0.15 g at 1.8 Hz, lateral sway ±0.08 g at 0.9 Hz (one
/// period per stride). Head motion: yaw (looking around) ±0.6 rad at 0.07 Hz plus ±0.05 rad
/// at 0.9 Hz; pitch about 0.1 rad, ±0.25 rad at 0.13 Hz plus a ±0.05 rad nod at 1.8 Hz; roll
/// ±0.06 rad at 0.9 Hz plus ±0.08 rad at 0.19 Hz. Mounted with a rotation vector
/// (0.2, −0.3, 0.1) rad. Consumer sensors.
pub fn walking() -> Scenario {
    Scenario {
        name: "walking",
        summary: "1.8 Hz steps: +-0.3 g vertical, forward and lateral sway, head tilts",
        rate_hz: 100.0,
        duration_s: 90.0,
        trajectory: Trajectory {
            rotations: vec![
                rot(
                    Z,
                    0.0,
                    0.0,
                    vec![Sine::new(0.6, 0.07, 0.0), Sine::new(0.05, 0.9, 0.3)],
                ),
                rot(
                    Y,
                    0.1,
                    0.0,
                    vec![Sine::new(0.25, 0.13, 0.4), Sine::new(0.05, 1.8, 0.8)],
                ),
                rot(
                    X,
                    0.0,
                    0.0,
                    vec![Sine::new(0.06, 0.9, 0.3), Sine::new(0.08, 0.19, 0.0)],
                ),
            ],
            mount: quat_exp([0.2, -0.3, 0.1]),
            acc_earth: [
                vec![Sine::new(0.15, 1.8, 1.2)],
                vec![Sine::new(0.08, 0.9, 0.0)],
                vec![Sine::new(0.3, 1.8, 0.0), Sine::new(0.06, 3.6, 0.5)],
            ],
            acc_sensor: [vec![], vec![], vec![]],
            onset: Some(Onset {
                start_s: 3.0,
                ramp_s: 1.5,
            }),
        },
        accelerometer: Accelerometer::consumer(),
        gyroscope: consumer_gyro(),
        seed: 9,
    }
}

/// The whole suite, in a fixed order.
pub fn all() -> Vec<Scenario> {
    vec![
        still_then_moving(),
        moving_start(),
        acc_gain_offset(),
        gyro_bias_drift(),
        vibration_40hz(),
        fast_spin(),
        fast_spin_saturated(),
        rate_50hz(),
        rate_100hz(),
        rate_285hz(),
        rate_1000hz(),
        walking(),
    ]
}

/// The scenario of the suite named `name`, if any.
pub fn by_name(name: &str) -> Option<Scenario> {
    all().into_iter().find(|s| s.name == name)
}
