//! The peers measured beside inclino: Madgwick and Mahony from the `ahrs` crate (IMU update
//! only), accelerometer-only tilt, and gyro-only integration. All in f64.

use ahrs::{Ahrs, Madgwick, Mahony};
use nalgebra::{UnitQuaternion, Vector3};

use crate::data::up_from_quaternion;

/// A peer method and its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Peer {
    /// Madgwick's gradient-descent filter with gain `beta`.
    Madgwick {
        /// Filter gain (the crate's default is 0.1).
        beta: f64,
    },
    /// Mahony's complementary filter with proportional and integral gains.
    Mahony {
        /// Proportional gain (the crate's default is 0.5).
        kp: f64,
        /// Integral gain (the crate's default is 0).
        ki: f64,
    },
    /// The normalised accelerometer sample (the last valid one if a sample is zero).
    AccelOnly,
    /// Integrates the gyroscope from the first accelerometer direction, exact rotation per step.
    GyroOnly,
}

impl Peer {
    /// Name for the `form` column.
    pub fn name(&self) -> &'static str {
        match self {
            Peer::Madgwick { .. } => "Madgwick(ahrs)",
            Peer::Mahony { .. } => "Mahony(ahrs)",
            Peer::AccelOnly => "accel-only",
            Peer::GyroOnly => "gyro-only",
        }
    }
    /// Parameters for the `options` column.
    pub fn options(&self) -> String {
        match self {
            Peer::Madgwick { beta } => format!("beta={beta}"),
            Peer::Mahony { kp, ki } => format!("kp={kp} ki={ki}"),
            Peer::AccelOnly | Peer::GyroOnly => "-".into(),
        }
    }
}

fn normalize(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| v.map(|c| c / n))
}

/// The sensor-to-earth quaternion that maps the measured up direction `a` (sensor frame) onto
/// earth z: the natural start for the quaternion filters (inclino starts from `a` too).
fn initial_quaternion(a: [f64; 3]) -> UnitQuaternion<f64> {
    let v = Vector3::new(a[0], a[1], a[2]);
    UnitQuaternion::rotation_between(&v, &Vector3::z()).unwrap_or_else(|| {
        // `a` points straight down: half a turn about x.
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn quat_up(q: &UnitQuaternion<f64>) -> [f64; 3] {
    up_from_quaternion(q.w, q.i, q.j, q.k)
}

/// Rotates `r` (a vector fixed in the earth frame, seen in the sensor frame) over one step of
/// the angular rate `w` (rad/s): dR/dt = −ω × R, integrated exactly (Rodrigues).
pub fn rotate_earth_vector(r: [f64; 3], w: [f64; 3], dt: f64) -> [f64; 3] {
    let wn = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let theta = -wn * dt;
    if wn == 0.0 || !theta.is_finite() {
        return r;
    }
    let k = w.map(|c| c / wn);
    let (s, c) = theta.sin_cos();
    let kxr = [
        k[1] * r[2] - k[2] * r[1],
        k[2] * r[0] - k[0] * r[2],
        k[0] * r[1] - k[1] * r[0],
    ];
    let kdr = k[0] * r[0] + k[1] * r[1] + k[2] * r[2];
    [0, 1, 2].map(|i| r[i] * c + kxr[i] * s + k[i] * kdr * (1.0 - c))
}

/// A running peer: feed it samples, read the estimated up direction.
pub enum PeerState {
    /// Madgwick.
    Madgwick(Box<Madgwick<f64>>),
    /// Mahony.
    Mahony(Box<Mahony<f64>>),
    /// Accelerometer only: the last valid direction.
    AccelOnly([f64; 3]),
    /// Gyro only: the integrated direction and the sample period.
    GyroOnly([f64; 3], f64),
}

impl PeerState {
    /// Starts `peer` from the first sample's accelerometer (in g) with sample period `dt` (s).
    pub fn new(peer: Peer, first_acc: [f64; 3], dt: f64) -> PeerState {
        let a = normalize(first_acc).unwrap_or([0.0, 0.0, 1.0]);
        let q = initial_quaternion(a);
        match peer {
            Peer::Madgwick { beta } => {
                PeerState::Madgwick(Box::new(Madgwick::new_with_quat(dt, beta, q)))
            }
            Peer::Mahony { kp, ki } => {
                PeerState::Mahony(Box::new(Mahony::new_with_quat(dt, kp, ki, q)))
            }
            Peer::AccelOnly => PeerState::AccelOnly(a),
            Peer::GyroOnly => PeerState::GyroOnly(a, dt),
        }
    }

    /// The current estimate of earth "up" in the sensor frame.
    pub fn up(&self) -> [f64; 3] {
        match self {
            PeerState::Madgwick(f) => quat_up(&f.quat),
            PeerState::Mahony(f) => quat_up(&f.quat),
            PeerState::AccelOnly(a) => *a,
            PeerState::GyroOnly(r, _) => *r,
        }
    }

    /// One step with the next sample: `acc` in g, `gyr` in rad/s. (The first sample only
    /// initialises, in [`PeerState::new`], as it does for inclino.)
    pub fn step(&mut self, acc: [f64; 3], gyr: [f64; 3]) -> [f64; 3] {
        let g = Vector3::new(gyr[0], gyr[1], gyr[2]);
        let a = Vector3::new(acc[0], acc[1], acc[2]);
        match self {
            PeerState::Madgwick(f) => {
                // A zero accelerometer makes update_imu return an error before its gyro step
                // (STYLE.md, practice 6): integrate the gyro alone then.
                if f.update_imu(&g, &a).is_err() {
                    f.update_gyro(&g);
                }
                quat_up(&f.quat)
            }
            PeerState::Mahony(f) => {
                if f.update_imu(&g, &a).is_err() {
                    f.update_gyro(&g);
                }
                quat_up(&f.quat)
            }
            PeerState::AccelOnly(last) => {
                if let Some(n) = normalize(acc) {
                    *last = n;
                }
                *last
            }
            PeerState::GyroOnly(r, dt) => {
                *r = rotate_earth_vector(*r, gyr, *dt);
                // Renormalise against rounding drift (the rotation preserves length exactly in
                // exact arithmetic).
                if let Some(n) = normalize(*r) {
                    *r = n;
                }
                *r
            }
        }
    }
}
