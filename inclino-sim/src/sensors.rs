//! Sensor models: an accelerometer (g) and a gyroscope (rad/s) sampled along a trajectory.
//!
//! Accelerometer, sample `k` at `t_k = k / rate`: the specific force in the sensor frame,
//! `f = R_sb^T (lin_acc + g_up)` with `g_up = [0, 0, 1]` g, read as
//! `acc = gain ⊙ f + offset + noise`, then clipped to `±range_g` per axis.
//!
//! Gyroscope, sample `k`: `gyr = ω̄_k + bias(t_k) + noise`, clipped to `±range_rad_s`, where
//! `ω̄_k` is the constant body rate that carries the true orientation exactly from `t_{k−1}` to
//! `t_k` (`q_k = q_{k−1} ⊗ exp(ω̄_k T)`, `T = 1 / rate`): what an ideal gyro whose output is
//! averaged over the sample period reports, and what a filter integrating each sample over
//! one period needs to follow the truth without discretisation error. It differs from the
//! instantaneous rate `ω(t_k − T/2)` by O(T²).
//!
//! White noise is Gaussian with a standard deviation `density · sqrt(rate / 2)` (the noise
//! density over the Nyquist band), so the same sensor is noisier per sample at a higher rate.
//! (A real sensor whose digital low-pass is narrower than the Nyquist band has less noise per
//! sample at its higher output rates than this model gives.)

use crate::rng::SplitMix64;
use crate::trajectory::{quat_conj, quat_log, quat_mul, quat_rotate_inv, up_from_quat, Trajectory};
use crate::Recording;

/// Standard deviation (unit of `density` times √Hz) of white noise of `density` (unit/√Hz)
/// sampled at `rate_hz` (Hz): `density · sqrt(rate_hz / 2)`.
pub fn noise_rms(density: f64, rate_hz: f64) -> f64 {
    density * libm::sqrt(rate_hz / 2.0)
}

/// The noise density (unit/√Hz) whose samples at `rate_hz` (Hz) have the standard deviation
/// `rms` (unit): the inverse of [`noise_rms`].
pub fn density_for_rms(rms: f64, rate_hz: f64) -> f64 {
    rms / libm::sqrt(rate_hz / 2.0)
}

/// Accelerometer errors and limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Accelerometer {
    /// Per-axis scale (dimensionless; 1 is exact).
    pub gain: [f64; 3],
    /// Per-axis offset (g).
    pub offset_g: [f64; 3],
    /// White-noise density (g/√Hz).
    pub noise_density_g: f64,
    /// Full-scale range (g): readings are clipped to ±range; `f64::INFINITY` for none.
    pub range_g: f64,
}

impl Accelerometer {
    /// An exact accelerometer: unit gain, no offset, no noise, no range limit.
    pub fn ideal() -> Accelerometer {
        Accelerometer {
            gain: [1.0; 3],
            offset_g: [0.0; 3],
            noise_density_g: 0.0,
            range_g: f64::INFINITY,
        }
    }

    /// A calibrated consumer MEMS accelerometer: 0.003 g RMS noise at 100 Hz, ±16 g range.
    pub fn consumer() -> Accelerometer {
        Accelerometer {
            noise_density_g: density_for_rms(0.003, 100.0),
            range_g: 16.0,
            ..Accelerometer::ideal()
        }
    }
}

/// Gyroscope bias as a function of time (all rad/s): `constant + amplitude · sin(2π t /
/// period_s + phase_rad)` per axis, plus a random walk of `random_walk` rad/s per √s
/// starting at 0.
#[derive(Clone, Debug, PartialEq)]
pub struct GyroBias {
    /// Constant part (rad/s).
    pub constant_rad_s: [f64; 3],
    /// Amplitude of the slow sinusoidal drift per axis (rad/s).
    pub drift_amplitude_rad_s: [f64; 3],
    /// Period of the drift (s).
    pub drift_period_s: f64,
    /// Phase of the drift at `t = 0` (rad).
    pub drift_phase_rad: f64,
    /// Random-walk intensity (rad/s per √s); 0 for none.
    pub random_walk_rad_s_per_sqrt_s: f64,
}

impl GyroBias {
    /// No bias at all.
    pub fn zero() -> GyroBias {
        GyroBias::constant([0.0; 3])
    }

    /// A constant bias (rad/s).
    pub fn constant(bias_rad_s: [f64; 3]) -> GyroBias {
        GyroBias {
            constant_rad_s: bias_rad_s,
            drift_amplitude_rad_s: [0.0; 3],
            drift_period_s: 1.0,
            drift_phase_rad: 0.0,
            random_walk_rad_s_per_sqrt_s: 0.0,
        }
    }

    /// A bias that moves smoothly (half a cosine period) from `start_rad_s` at `t = 0` to
    /// `start_rad_s + change_rad_s` at `t = over_s` (rad/s, rad/s, s), and back after that.
    pub fn drifting(start_rad_s: [f64; 3], change_rad_s: [f64; 3], over_s: f64) -> GyroBias {
        GyroBias {
            constant_rad_s: [0, 1, 2].map(|k| start_rad_s[k] + 0.5 * change_rad_s[k]),
            drift_amplitude_rad_s: change_rad_s.map(|c| 0.5 * c),
            drift_period_s: 2.0 * over_s,
            drift_phase_rad: -core::f64::consts::FRAC_PI_2,
            random_walk_rad_s_per_sqrt_s: 0.0,
        }
    }

    /// The deterministic part of the bias at `t_s` (s), in rad/s.
    pub fn deterministic(&self, t_s: f64) -> [f64; 3] {
        let s =
            libm::sin(core::f64::consts::TAU * t_s / self.drift_period_s + self.drift_phase_rad);
        [0, 1, 2].map(|k| self.constant_rad_s[k] + self.drift_amplitude_rad_s[k] * s)
    }
}

/// Gyroscope errors and limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Gyroscope {
    /// Bias over time.
    pub bias: GyroBias,
    /// White-noise density (rad/s/√Hz).
    pub noise_density_rad_s: f64,
    /// Full-scale range (rad/s): readings are clipped to ±range; `f64::INFINITY` for none.
    pub range_rad_s: f64,
}

impl Gyroscope {
    /// An exact gyroscope: no bias, no noise, no range limit.
    pub fn ideal() -> Gyroscope {
        Gyroscope {
            bias: GyroBias::zero(),
            noise_density_rad_s: 0.0,
            range_rad_s: f64::INFINITY,
        }
    }

    /// A consumer MEMS gyroscope: 0.005 rad/s RMS noise at 100 Hz, the constant `bias_rad_s`
    /// (rad/s), ±2000 °/s range.
    pub fn consumer(bias_rad_s: [f64; 3]) -> Gyroscope {
        Gyroscope {
            bias: GyroBias::constant(bias_rad_s),
            noise_density_rad_s: density_for_rms(0.005, 100.0),
            range_rad_s: 2000.0_f64.to_radians(),
        }
    }
}

/// Truth thresholds for [`Recording::moving`]: a sample is moving when the true body rate
/// exceeds this (rad/s)...
pub const MOVING_RATE_RAD_S: f64 = 0.005;
/// ... or the true linear acceleration exceeds this (g).
pub const MOVING_ACC_G: f64 = 0.005;

/// Clips each component to ±range; returns the clipped vector and whether any component's
/// magnitude exceeded the range.
fn saturate(v: [f64; 3], range: f64) -> ([f64; 3], bool) {
    let over = v.iter().any(|c| c.abs() > range);
    (v.map(|c| c.clamp(-range, range)), over)
}

/// Samples `trajectory` at `rate_hz` (Hz) for `duration_s` (s), from `t = 0`, through the two
/// sensor models, with noise drawn from `seed`. The number of samples is
/// `floor(duration_s · rate_hz) + 1`.
pub fn simulate(
    name: &str,
    trajectory: &Trajectory,
    acc: &Accelerometer,
    gyr: &Gyroscope,
    rate_hz: f64,
    duration_s: f64,
    seed: u64,
) -> Recording {
    let n = libm::floor(duration_s * rate_hz) as usize + 1;
    let dt = 1.0 / rate_hz;
    let acc_sigma = noise_rms(acc.noise_density_g, rate_hz);
    let gyr_sigma = noise_rms(gyr.noise_density_rad_s, rate_hz);
    let walk_sigma = gyr.bias.random_walk_rad_s_per_sqrt_s * libm::sqrt(dt);
    // One stream per noise source: switching one off leaves the others' draws unchanged.
    let mut rng_acc = SplitMix64::stream(seed, 1);
    let mut rng_gyr = SplitMix64::stream(seed, 2);
    let mut rng_walk = SplitMix64::stream(seed, 3);
    let mut walk = [0.0; 3];

    let mut rec = Recording::with_capacity(name, rate_hz, n);
    let mut q_prev = trajectory.orientation(-dt);
    for k in 0..n {
        let t = k as f64 / rate_hz;
        let st = trajectory.state(t);
        let up = up_from_quat(st.q);

        // Accelerometer: specific force in the sensor frame, in g.
        let lin_s = quat_rotate_inv(st.q, st.lin_acc_earth_g);
        let f = [0, 1, 2].map(|i| lin_s[i] + up[i]);
        let na = rng_acc.gaussian3();
        let a_raw = [0, 1, 2].map(|i| acc.gain[i] * f[i] + acc.offset_g[i] + acc_sigma * na[i]);
        let (a, a_sat) = saturate(a_raw, acc.range_g);

        // Gyroscope: the exact mean rate over the last period, plus bias and noise.
        let w_mean = quat_log(quat_mul(quat_conj(q_prev), st.q)).map(|c| c / dt);
        q_prev = st.q;
        if k > 0 {
            let nw = rng_walk.gaussian3();
            walk = [0, 1, 2].map(|i| walk[i] + walk_sigma * nw[i]);
        }
        let b_det = gyr.bias.deterministic(t);
        let bias = [0, 1, 2].map(|i| b_det[i] + walk[i]);
        let ng = rng_gyr.gaussian3();
        let g_raw = [0, 1, 2].map(|i| w_mean[i] + bias[i] + gyr_sigma * ng[i]);
        let (g, g_sat) = saturate(g_raw, gyr.range_rad_s);

        let moving = crate::trajectory::norm(st.rate_rad_s) > MOVING_RATE_RAD_S
            || crate::trajectory::norm(st.lin_acc_earth_g) > MOVING_ACC_G;

        rec.t_s.push(t);
        rec.acc_g.push(a);
        rec.gyr_rad_s.push(g);
        rec.up_truth.push(up);
        rec.quat_truth.push(st.q);
        rec.rate_truth_rad_s.push(st.rate_rad_s);
        rec.gyr_bias_rad_s.push(bias);
        rec.moving.push(moving);
        rec.acc_saturated.push(a_sat);
        rec.gyr_saturated.push(g_sat);
    }
    rec
}
