//! Orientation and translation of the sensor as closed-form functions of time, with their
//! exact derivatives.
//!
//! Conventions (the project's): a quaternion `[w, x, y, z]` maps sensor-frame vectors to the
//! earth frame (`v_earth = q v_sensor q*`); earth z points up. The body angular rate ω is
//! defined by `dq/dt = ½ q ⊗ (0, ω)`, right-handed about the sensor axes, so a vector fixed in
//! the earth frame, seen in the sensor frame, obeys `dR/dt = −ω × R`. "Up" in the sensor frame
//! is `R_sb^T e_z`, the third row of the rotation matrix of `q`.
//!
//! The orientation is a product of rotations about fixed axes, each by a smooth angle `θ_i(t)`:
//! `q(t) = q_1(t) ⊗ q_2(t) ⊗ … ⊗ q_n(t)`, `q_i = exp(θ_i k_i / 2)`. Its body rate is exact:
//! `ω = Σ_i S_i^* (θ_i' k_i) S_i` with `S_i = q_{i+1} ⊗ … ⊗ q_n`.

use core::f64::consts::{PI, TAU};

/// A quaternion `[w, x, y, z]` (dimensionless).
pub type Quat = [f64; 4];

/// The identity rotation.
pub const QUAT_IDENTITY: Quat = [1.0, 0.0, 0.0, 0.0];

/// Hamilton product `a ⊗ b`.
pub fn quat_mul(a: Quat, b: Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// Conjugate (the inverse of a unit quaternion).
pub fn quat_conj(q: Quat) -> Quat {
    [q[0], -q[1], -q[2], -q[3]]
}

/// `q` scaled to unit norm (the identity if `q` is zero or not finite).
pub fn quat_normalize(q: Quat) -> Quat {
    let n = libm::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if n > 0.0 && n.is_finite() {
        q.map(|c| c / n)
    } else {
        QUAT_IDENTITY
    }
}

/// Rotates `v` by the unit quaternion `q`: `q v q*` (same unit as `v`).
pub fn quat_rotate(q: Quat, v: [f64; 3]) -> [f64; 3] {
    let p = quat_mul(quat_mul(q, [0.0, v[0], v[1], v[2]]), quat_conj(q));
    [p[1], p[2], p[3]]
}

/// Rotates `v` by the inverse of the unit quaternion `q`: `q* v q` (same unit as `v`).
pub fn quat_rotate_inv(q: Quat, v: [f64; 3]) -> [f64; 3] {
    quat_rotate(quat_conj(q), v)
}

/// The unit quaternion of a rotation by `angle_rad` about the unit `axis`.
pub fn quat_from_axis_angle(axis: [f64; 3], angle_rad: f64) -> Quat {
    let (s, c) = (libm::sin(angle_rad / 2.0), libm::cos(angle_rad / 2.0));
    [c, axis[0] * s, axis[1] * s, axis[2] * s]
}

/// The unit quaternion of the rotation vector `r` (rad): a rotation by `|r|` about `r / |r|`.
pub fn quat_exp(r: [f64; 3]) -> Quat {
    let n = norm(r);
    if n == 0.0 {
        return QUAT_IDENTITY;
    }
    quat_from_axis_angle(r.map(|c| c / n), n)
}

/// The rotation vector (rad) of the unit quaternion `q`, angle in `[0, π]`.
pub fn quat_log(q: Quat) -> [f64; 3] {
    let q = if q[0] < 0.0 { q.map(|c| -c) } else { q };
    let v = [q[1], q[2], q[3]];
    let s = norm(v);
    if s == 0.0 {
        return [0.0; 3];
    }
    let angle = 2.0 * libm::atan2(s, q[0]);
    v.map(|c| c * angle / s)
}

/// Earth "up" in the sensor frame (unit) of the sensor-to-earth quaternion `q`:
/// `[2(xz − wy), 2(yz + wx), w² − x² − y² + z²]`.
pub fn up_from_quat(q: Quat) -> [f64; 3] {
    let [w, x, y, z] = q;
    [
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        w * w - x * x - y * y + z * z,
    ]
}

/// Euclidean norm (same unit as `v`).
pub fn norm(v: [f64; 3]) -> f64 {
    libm::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}

/// `v / |v|` (the zero vector if `v` is zero).
pub fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = norm(v);
    if n == 0.0 {
        v
    } else {
        v.map(|c| c / n)
    }
}

/// One sinusoid `amplitude · sin(2π freq_hz · t + phase_rad)`; `amplitude` carries the unit of
/// the quantity it builds (rad for an angle, g for an acceleration).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sine {
    /// Amplitude (unit of the quantity).
    pub amplitude: f64,
    /// Frequency (Hz).
    pub freq_hz: f64,
    /// Phase at `t = 0` (rad).
    pub phase_rad: f64,
}

impl Sine {
    /// A sinusoid of `amplitude` (unit of the quantity) at `freq_hz` (Hz), phase `phase_rad`.
    pub const fn new(amplitude: f64, freq_hz: f64, phase_rad: f64) -> Sine {
        Sine {
            amplitude,
            freq_hz,
            phase_rad,
        }
    }

    /// Value at `t_s` (s), unit of the amplitude.
    pub fn value(&self, t_s: f64) -> f64 {
        self.amplitude * libm::sin(TAU * self.freq_hz * t_s + self.phase_rad)
    }

    /// Time derivative at `t_s` (s), unit of the amplitude per second.
    pub fn derivative(&self, t_s: f64) -> f64 {
        self.amplitude * TAU * self.freq_hz * libm::cos(TAU * self.freq_hz * t_s + self.phase_rad)
    }
}

/// Sum of sinusoids (unit of their amplitudes) at `t_s` (s).
fn sines_value(terms: &[Sine], t_s: f64) -> f64 {
    terms.iter().map(|s| s.value(t_s)).sum()
}

/// An angle `offset_rad + rate_rad_s · t + Σ sines` (rad) as a function of time `t` (s).
#[derive(Clone, Debug, PartialEq)]
pub struct Angle {
    /// Constant part (rad).
    pub offset_rad: f64,
    /// Constant rate (rad/s).
    pub rate_rad_s: f64,
    /// Oscillating part (amplitudes in rad).
    pub sines: Vec<Sine>,
}

impl Angle {
    /// A constant angle (rad).
    pub fn constant(offset_rad: f64) -> Angle {
        Angle {
            offset_rad,
            rate_rad_s: 0.0,
            sines: Vec::new(),
        }
    }
}

/// A rotation about a fixed unit axis by a time-varying angle.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisRotation {
    /// Unit axis (dimensionless).
    pub axis: [f64; 3],
    /// The angle about it.
    pub angle: Angle,
}

/// When the motion starts: nothing moves before `start_s` (s); from there the moving parts
/// (rates, sinusoids, accelerations) are multiplied by a raised-cosine ramp rising from 0 to 1
/// over `ramp_s` (s), measured from `start_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onset {
    /// Start of the motion (s).
    pub start_s: f64,
    /// Length of the ramp (s); 0 for a sudden start.
    pub ramp_s: f64,
}

impl Onset {
    /// The ramp `e(t)` (dimensionless, 0 to 1) and its derivative (1/s) at `t_s` (s).
    fn envelope(&self, t_s: f64) -> (f64, f64) {
        let u = t_s - self.start_s;
        if u <= 0.0 {
            (0.0, 0.0)
        } else if u >= self.ramp_s {
            (1.0, 0.0)
        } else {
            let x = PI * u / self.ramp_s;
            (
                0.5 * (1.0 - libm::cos(x)),
                0.5 * PI / self.ramp_s * libm::sin(x),
            )
        }
    }
}

/// A rigid-body trajectory of the sensor in closed form.
///
/// Orientation: `q(t) = rotations[0](t) ⊗ rotations[1](t) ⊗ … ⊗ mount`, where each
/// rotation's moving part (rate and sinusoids, not its offset) is scaled by the onset ramp and
/// measured in time from the onset start. Linear acceleration of the sensor in the earth
/// frame (g): `e(t) · (Σ acc_earth + R(t) Σ acc_sensor)`, where `acc_sensor` are terms fixed
/// to the sensor axes (a vibrating mount) and `R(t)` the rotation of `q(t)`. Any such function
/// of time is the acceleration of some translation (its double integral), so the specific
/// force the accelerometer sees follows exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Rotations about fixed axes, outermost (earth side) first.
    pub rotations: Vec<AxisRotation>,
    /// Constant rotation on the sensor side: how the sensor is mounted on the moving body.
    pub mount: Quat,
    /// Earth-frame linear acceleration terms per axis x, y, z (amplitudes in g).
    pub acc_earth: [Vec<Sine>; 3],
    /// Sensor-frame linear acceleration terms per sensor axis (amplitudes in g).
    pub acc_sensor: [Vec<Sine>; 3],
    /// Start of the motion; `None`: moving from `t = 0` on (and before).
    pub onset: Option<Onset>,
}

/// The exact state of a trajectory at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Orientation, sensor to earth (unit quaternion `[w, x, y, z]`).
    pub q: Quat,
    /// Body angular rate about the sensor axes (rad/s).
    pub rate_rad_s: [f64; 3],
    /// Linear acceleration of the sensor in the earth frame (g).
    pub lin_acc_earth_g: [f64; 3],
}

impl Trajectory {
    fn envelope(&self, t_s: f64) -> (f64, f64, f64) {
        match self.onset {
            None => (1.0, 0.0, t_s),
            Some(o) => {
                let (e, de) = o.envelope(t_s);
                (e, de, t_s - o.start_s)
            }
        }
    }

    /// Orientation at `t_s` (s), sensor to earth.
    pub fn orientation(&self, t_s: f64) -> Quat {
        self.state(t_s).q
    }

    /// Orientation, body rate and linear acceleration at `t_s` (s), all exact.
    pub fn state(&self, t_s: f64) -> State {
        let (e, de, u) = self.envelope(t_s);
        // Angles and rates of each factor.
        let factors: Vec<(Quat, [f64; 3])> = self
            .rotations
            .iter()
            .map(|r| {
                let moving = r.angle.rate_rad_s * u + sines_value(&r.angle.sines, u);
                let d_moving =
                    r.angle.rate_rad_s + r.angle.sines.iter().map(|s| s.derivative(u)).sum::<f64>();
                let theta = r.angle.offset_rad + e * moving;
                let dtheta = de * moving + e * d_moving;
                (
                    quat_from_axis_angle(r.axis, theta),
                    r.axis.map(|c| c * dtheta),
                )
            })
            .collect();
        // Right to left: S accumulates the factors to the right of the current one.
        let mut s = self.mount;
        let mut rate = [0.0; 3];
        for (qi, wi) in factors.iter().rev() {
            let w_body = quat_rotate_inv(s, *wi);
            rate = [0, 1, 2].map(|k| rate[k] + w_body[k]);
            s = quat_mul(*qi, s);
        }
        let q = quat_normalize(s);
        let a_e = [0, 1, 2].map(|k| sines_value(&self.acc_earth[k], u));
        let a_s = [0, 1, 2].map(|k| sines_value(&self.acc_sensor[k], u));
        let a_s_e = quat_rotate(q, a_s);
        let lin = [0, 1, 2].map(|k| e * (a_e[k] + a_s_e[k]));
        State {
            q,
            rate_rad_s: rate,
            lin_acc_earth_g: lin,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_trajectory(onset: Option<Onset>) -> Trajectory {
        Trajectory {
            rotations: vec![
                AxisRotation {
                    axis: [0.0, 0.0, 1.0],
                    angle: Angle {
                        offset_rad: 0.3,
                        rate_rad_s: 0.4,
                        sines: vec![Sine::new(0.7, 0.11, 0.2)],
                    },
                },
                AxisRotation {
                    axis: [0.0, 1.0, 0.0],
                    angle: Angle {
                        offset_rad: -0.2,
                        rate_rad_s: 0.0,
                        sines: vec![Sine::new(0.5, 0.3, 1.0), Sine::new(0.1, 1.7, 0.0)],
                    },
                },
                AxisRotation {
                    axis: unit([1.0, 0.2, -0.3]),
                    angle: Angle {
                        offset_rad: 0.1,
                        rate_rad_s: 0.0,
                        sines: vec![Sine::new(0.6, 0.23, 2.0)],
                    },
                },
            ],
            mount: quat_exp([0.2, -0.4, 0.1]),
            acc_earth: [vec![Sine::new(0.1, 0.5, 0.0)], vec![], vec![]],
            acc_sensor: [vec![], vec![Sine::new(0.2, 3.0, 0.0)], vec![]],
            onset,
        }
    }

    /// The analytic body rate equals the finite-difference rate of the orientation:
    /// `ω ≈ 2 vec(q(t−h)* ⊗ q(t+h)) / (2h)` (error O(h²)).
    #[test]
    fn body_rate_matches_finite_difference() {
        for onset in [
            None,
            Some(Onset {
                start_s: 2.0,
                ramp_s: 1.5,
            }),
        ] {
            let traj = sample_trajectory(onset);
            let h = 1e-5;
            for i in 0..400 {
                let t = 0.0137 + i as f64 * 0.05;
                let qa = traj.orientation(t - h);
                let qb = traj.orientation(t + h);
                let fd = quat_log(quat_mul(quat_conj(qa), qb)).map(|c| c / (2.0 * h));
                let w = traj.state(t).rate_rad_s;
                for k in 0..3 {
                    assert!((fd[k] - w[k]).abs() < 1e-7, "t={t} fd={fd:?} w={w:?}");
                }
            }
        }
    }

    /// Up in the sensor frame obeys dR/dt = −ω × R.
    #[test]
    fn up_obeys_kinematics() {
        let traj = sample_trajectory(None);
        let h = 1e-5;
        for i in 0..200 {
            let t = 0.02 + i as f64 * 0.1;
            let ua = up_from_quat(traj.orientation(t - h));
            let ub = up_from_quat(traj.orientation(t + h));
            let du = [0, 1, 2].map(|k| (ub[k] - ua[k]) / (2.0 * h));
            let u = up_from_quat(traj.orientation(t));
            let w = traj.state(t).rate_rad_s;
            let minus_w_cross_u = [
                -(w[1] * u[2] - w[2] * u[1]),
                -(w[2] * u[0] - w[0] * u[2]),
                -(w[0] * u[1] - w[1] * u[0]),
            ];
            for k in 0..3 {
                assert!((du[k] - minus_w_cross_u[k]).abs() < 1e-7);
            }
        }
    }

    #[test]
    fn still_before_onset() {
        let traj = sample_trajectory(Some(Onset {
            start_s: 2.0,
            ramp_s: 1.0,
        }));
        let s0 = traj.state(0.5);
        let s1 = traj.state(1.9);
        assert_eq!(s0.q, s1.q);
        assert_eq!(s0.rate_rad_s, [0.0; 3]);
        assert_eq!(s0.lin_acc_earth_g, [0.0; 3]);
        assert!(norm(traj.state(3.5).rate_rad_s) > 0.01);
    }

    #[test]
    fn exp_log_round_trip() {
        let r = [0.3, -1.2, 2.0];
        let back = quat_log(quat_exp(r));
        for k in 0..3 {
            assert!((back[k] - r[k]).abs() < 1e-14);
        }
    }

    #[test]
    fn up_formula_is_inverse_rotation_of_z() {
        let q = quat_exp([0.4, 1.1, -0.7]);
        let a = up_from_quat(q);
        let b = quat_rotate_inv(q, [0.0, 0.0, 1.0]);
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-15);
        }
    }
}
