//! Gyro bias without a still start: a rest detector on the gyro alone (as Fusion's
//! `FusionOffset`), and a correction during motion from the accelerometer's disagreement
//! with `Rest` (the integral term of a PI observer, as Mahony's filter; VQF estimates the
//! bias in motion too).

use super::bias::{q16, TiltAtRest, TILT_TAU_AT_REST_S};
use super::GyroStage;
use crate::error::ConfigError;
use crate::estimator::{cross, sub3, within, AccWeight, StepCoefs};
use crate::scalar::{map3, AccCoef, Coef, Scalar, Value};

/// The settings of [`BiasTracker`], in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasTracking {
    /// Rest detector: every component of the gyro reading minus the bias, low-passed with
    /// [`BiasTracking::rest_filter_s`], below this, rad/s (> 0).
    pub rest_rate_rad_s: f64,
    /// Time constant of that low-pass, s (> 0): it takes the white noise out of the test, so
    /// that the same threshold works from 50 Hz to 1 kHz.
    pub rest_filter_s: f64,
    /// Rest detector, optional: every component of the accelerometer reading minus its
    /// low-pass (same time constant) below this, g (`None`: the gyro alone). A steadiness
    /// test, not a magnitude test: an accelerometer with a gain or offset error still passes
    /// at rest, while a slow rotation that the gyro test alone takes for bias does not.
    pub rest_accel_g: Option<f64>,
    /// Rest detector: the condition held for this long before the bias follows the gyro, s
    /// (≥ 0).
    pub rest_time_s: f64,
    /// Time constant of the bias following the (low-passed) gyro at rest, s (> 0).
    pub rest_tau_s: f64,
    /// Time constant of the correction in motion, s (`None`: at rest only). The bias moves by
    /// `(Rest × vote)·(T/τ)/motion_tau_s`, rad/s per step, where `Rest × vote` is the
    /// tilt error the accelerometer sees (rad) and `T/τ` the estimator's accelerometer weight:
    /// a bias error decays with about this time constant where it is observable (across
    /// gravity; the bias about gravity does not tilt the estimate).
    pub motion_tau_s: Option<f64>,
    /// The time constant of the correction in motion once the bias has been calibrated at
    /// rest, s (`None`: no correction in motion after a rest calibration). A rest
    /// calibration is better than what motion tells (linear accelerations pass into the
    /// correction), so this is longer than `motion_tau_s`.
    pub motion_tau_after_rest_s: Option<f64>,
    /// The largest bias estimate per axis, rad/s (> 0): a bound on what the correction in
    /// motion can reach.
    pub max_bias_rad_s: f64,
    /// Time constant of the tilt correction at rest, s (> 0; `None`: the estimator's weight
    /// at rest too): as [`GyroBias::tilt_tau_at_rest_s`](crate::GyroBias::tilt_tau_at_rest_s),
    /// once the rest condition has held for half of `rest_time_s` (the bias waits for all of
    /// it: a rest taken for one too early costs the tilt little, as the accelerometer is then
    /// only followed faster while the condition holds, but the bias would keep the error).
    pub tilt_tau_at_rest_s: Option<f64>,
    /// Length of the start-up phase, s (> 0; `None`: none). For this long after the start
    /// (or a reset), unless at rest, the estimate is the running mean of the gyro-turned
    /// samples (the accelerometer weight `1/n` at the `n`-th step, in octaves: `2^−j` from
    /// step `2^j` on, or the estimator's weight when larger), the accelerometer low-pass is
    /// bypassed and the correction in motion waits. A device that starts in motion has an
    /// uncalibrated bias and a first sample that is not gravity: the mean settles its tilt in
    /// about the time of the motion, where the weighted average alone would take its time
    /// constant, and the low-pass, whose second-order response to that first error would
    /// overshoot, and the correction in motion, which that error would drive the wrong way,
    /// start from a settled estimate.
    pub start_up_s: Option<f64>,
}

impl BiasTracking {
    /// Rest: the gyro low-passed with 0.1 s within 0.04 rad/s (2.3 deg/s) of the bias and
    /// the accelerometer within 0.05 g of its low-pass, held 1 s; the bias follows at rest
    /// with τ = 1 s; in motion with 10 s until a rest calibration, 300 s after one; at most
    /// 0.2 rad/s (11 deg/s); the tilt at rest with τ = 0.05 s; a start-up phase of 3 s.
    pub const DEFAULT: BiasTracking = BiasTracking {
        rest_rate_rad_s: 0.04,
        rest_filter_s: 0.1,
        rest_accel_g: Some(0.05),
        rest_time_s: 1.0,
        rest_tau_s: 1.0,
        motion_tau_s: Some(10.0),
        motion_tau_after_rest_s: Some(300.0),
        max_bias_rad_s: 0.2,
        tilt_tau_at_rest_s: Some(TILT_TAU_AT_REST_S),
        start_up_s: Some(3.0),
    };
}

impl Default for BiasTracking {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The bias-tracking stage: its settings as coefficients, and the estimate.
///
/// Calibrated ([`GyroStage::calibrated`], `Output::bias_calibrated`) once the bias has
/// followed the gyro at rest for three rest time constants in total (95 % of the way), or
/// the correction in motion has run for three motion time constants; a reset forgets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasTracker<T: Scalar> {
    rest_rate: Value<T>,
    /// The accelerometer's steadiness threshold and [`JUMP`] times it.
    rest_accel: Option<(Value<T>, Value<T>)>,
    /// [`JUMP`] times the rest rate (both jumps saturated to `T`'s range).
    rate_jump: Value<T>,
    max_bias: Value<T>,
    rest_needed_q16: u32,
    rest_done_needed_q16: u32,
    motion_done_needed_q16: u32,
    /// Per-second rates (`1/τ`) and their step fractions.
    filter_rate: Coef<T>,
    rest_rate_coef: Coef<T>,
    motion_rate: Option<Coef<T>>,
    rested_rate: Option<Coef<T>>,
    filter_k: AccCoef<T>,
    rest_k: AccCoef<T>,
    motion_k: AccCoef<T>,
    rested_k: AccCoef<T>,
    tilt: TiltAtRest<T>,
    /// The low-passed gyro, rad/s, with guard bits.
    lpf: [T::Acc; 3],
    /// The low-passed accelerometer, g, with guard bits.
    acc_lpf: [T::Acc; 3],
    bias: [T::Acc; 3],
    still_q16: u32,
    rest_done_q16: u32,
    motion_done_q16: u32,
    at_rest: bool,
    /// The rest condition has held for half the rest time (the tilt correction at rest).
    tilt_at_rest: bool,
    started: bool,
    /// The start-up phase's length (0: none) and clock, and steps since the start.
    start_up_needed_q16: u32,
    start_up_q16: u32,
    start_up_steps: u32,
    /// The last step was taken in the start-up phase.
    start_up: bool,
    /// The start-up weight of this octave of steps.
    start_up_w: AccWeight<T>,
}

/// A reading that differs from its low-pass by more than this many times the rest threshold
/// is motion, not noise: the low-pass restarts from it, so that rest after violent motion
/// is seen as soon as it begins rather than after the low-pass has crept back.
const JUMP: f64 = 16.0;

/// `x` in `T`, or `T`'s largest value when it does not fit.
const fn value_or_max<T: Scalar>(x: f64) -> Value<T> {
    match Value::from_f64(x) {
        Some(v) => v,
        None => Value::saturating_int(i32::MAX),
    }
}

const fn rate<T: Scalar>(tau_s: f64) -> Result<Coef<T>, ConfigError> {
    match Coef::from_f64(1.0 / tau_s) {
        Some(c) => Ok(c),
        None => Err(ConfigError::NotRepresentable),
    }
}

const fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

impl<T: Scalar> BiasTracker<T> {
    /// The stage with settings `s`: [`ConfigError::BiasTracking`] when a setting is out of
    /// its range, [`ConfigError::NotRepresentable`] when a value does not fit `T`.
    pub const fn new(s: BiasTracking) -> Result<Self, ConfigError> {
        let motion_ok = match (s.motion_tau_s, s.motion_tau_after_rest_s) {
            (Some(t), None) | (None, Some(t)) => positive(t),
            (Some(t), Some(u)) => positive(t) && positive(u),
            (None, None) => true,
        };
        if !(positive(s.rest_rate_rad_s)
            && positive(s.rest_filter_s)
            && s.rest_time_s.is_finite()
            && s.rest_time_s >= 0.0
            && positive(s.rest_tau_s)
            && motion_ok
            && positive(s.max_bias_rad_s)
            && match s.rest_accel_g {
                Some(g) => positive(g),
                None => true,
            }
            && match s.start_up_s {
                Some(t) => positive(t),
                None => true,
            })
        {
            return Err(ConfigError::BiasTracking);
        }
        let filter_rate = match rate::<T>(s.rest_filter_s) {
            Ok(c) => c,
            Err(e) => return Err(e),
        };
        let rest_rate_coef = match rate::<T>(s.rest_tau_s) {
            Ok(c) => c,
            Err(e) => return Err(e),
        };
        let (motion_rate, motion_done) = match s.motion_tau_s {
            Some(t) => match rate::<T>(t) {
                Ok(c) => (Some(c), q16(3.0 * t)),
                Err(e) => return Err(e),
            },
            None => (None, u32::MAX),
        };
        let rested_rate = match s.motion_tau_after_rest_s {
            Some(t) => match rate::<T>(t) {
                Ok(c) => Some(c),
                Err(e) => return Err(e),
            },
            None => None,
        };
        let tilt = match TiltAtRest::new(s.tilt_tau_at_rest_s, ConfigError::BiasTracking) {
            Ok(t) => t,
            Err(e) => return Err(e),
        };
        let rest_accel = match s.rest_accel_g {
            Some(g) => match Value::from_f64(g) {
                Some(v) => Some((v, value_or_max(JUMP * g))),
                None => return Err(ConfigError::NotRepresentable),
            },
            None => None,
        };
        match (
            Value::from_f64(s.rest_rate_rad_s),
            Value::from_f64(s.max_bias_rad_s),
        ) {
            (Some(rest_rate), Some(max_bias)) => Ok(BiasTracker {
                rest_rate,
                rest_accel,
                rate_jump: value_or_max(JUMP * s.rest_rate_rad_s),
                max_bias,
                rest_needed_q16: q16(s.rest_time_s),
                rest_done_needed_q16: q16(3.0 * s.rest_tau_s),
                motion_done_needed_q16: motion_done,
                filter_rate,
                rest_rate_coef,
                motion_rate,
                rested_rate,
                filter_k: AccCoef::ZERO,
                rest_k: AccCoef::ZERO,
                motion_k: AccCoef::ZERO,
                rested_k: AccCoef::ZERO,
                tilt,
                lpf: [T::ACC_ZERO; 3],
                acc_lpf: [T::ACC_ZERO; 3],
                bias: [T::ACC_ZERO; 3],
                still_q16: 0,
                rest_done_q16: 0,
                motion_done_q16: 0,
                at_rest: false,
                tilt_at_rest: false,
                started: false,
                start_up_needed_q16: match s.start_up_s {
                    Some(t) => q16(t),
                    None => 0,
                },
                start_up_q16: 0,
                start_up_steps: 0,
                start_up: false,
                start_up_w: AccWeight::ONE,
            }),
            _ => Err(ConfigError::NotRepresentable),
        }
    }

    /// Whether the last step was taken in the start-up phase
    /// ([`BiasTracking::start_up_s`]).
    pub fn in_start_up(&self) -> bool {
        self.start_up
    }

    /// Whether the last step was taken at rest (the bias followed the gyro).
    pub fn at_rest(&self) -> bool {
        self.at_rest
    }

    /// The bias, each component clamped to `±max_bias`.
    #[inline]
    fn clamp(&mut self) {
        // In place (a copy of the array is a `memcpy` call on AVR).
        let lim = self.max_bias.get();
        let mut i = 0;
        while i < 3 {
            let v = T::from_acc(self.bias[i]);
            if v > lim {
                self.bias[i] = lim.to_acc();
            } else if v < lim.neg_s() {
                self.bias[i] = lim.neg_s().to_acc();
            }
            i += 1;
        }
    }
}

impl<T: Scalar> GyroStage<T> for BiasTracker<T> {
    fn retime(&mut self, k: &StepCoefs<T>) {
        self.filter_k = self.filter_rate.step_fraction(k.dt).for_acc();
        self.rest_k = self.rest_rate_coef.step_fraction(k.dt).for_acc();
        self.motion_k = match self.motion_rate {
            Some(r) => r.step_fraction(k.w_acc).for_acc(),
            None => AccCoef::ZERO,
        };
        self.rested_k = match self.rested_rate {
            Some(r) => r.step_fraction(k.w_acc).for_acc(),
            None => AccCoef::ZERO,
        };
        self.tilt.retime(k);
    }

    #[cfg_attr(target_arch = "avr", inline(never))]
    fn correct(&mut self, gyro: [T; 3], accel: Option<([T; 3], T)>, k: &StepCoefs<T>) -> [T; 3] {
        if !self.started {
            // The low-passes start from the first readings.
            self.lpf = map3(gyro, T::to_acc);
            if let Some((a, _)) = accel {
                self.acc_lpf = map3(a, T::to_acc);
            }
            self.started = true;
        }
        let steady = match (self.rest_accel, accel) {
            (None, _) => true,
            (Some((lim, jump)), Some((a, _))) => {
                let [l0, l1, l2] = self.acc_lpf;
                let [f0, f1, f2] = map3(self.acc_lpf, T::from_acc);
                let [a0, a1, a2] = a;
                let (d0, d1, d2) = (a0.sub_s(f0), a1.sub_s(f1), a2.sub_s(f2));
                self.acc_lpf = [
                    T::acc_mul_coef(l0, d0, self.filter_k),
                    T::acc_mul_coef(l1, d1, self.filter_k),
                    T::acc_mul_coef(l2, d2, self.filter_k),
                ];
                if !within([d0, d1, d2], jump) {
                    self.acc_lpf = map3(a, T::to_acc);
                }
                let lim = lim.get();
                d0.abs_s() < lim && d1.abs_s() < lim && d2.abs_s() < lim
            }
            (Some(_), None) => false,
        };
        let [l0, l1, l2] = self.lpf;
        let [f0, f1, f2] = map3(self.lpf, T::from_acc);
        let [g0, g1, g2] = gyro;
        let (e0, e1, e2) = (g0.sub_s(f0), g1.sub_s(f1), g2.sub_s(f2));
        self.lpf = if within([e0, e1, e2], self.rate_jump) {
            [
                T::acc_mul_coef(l0, e0, self.filter_k),
                T::acc_mul_coef(l1, e1, self.filter_k),
                T::acc_mul_coef(l2, e2, self.filter_k),
            ]
        } else {
            map3(gyro, T::to_acc)
        };
        // A float low-pass fed a huge reading can overflow and stay NaN, or take minutes to
        // come back, which would keep the rest test false: beyond what a sensor reads
        // (4 g, 64 rad/s) it restarts from the reading instead.
        if !within(
            map3(self.lpf, T::from_acc),
            const { Value::saturating_int(64) },
        ) {
            self.lpf = map3(gyro, T::to_acc);
        }
        if !within(
            map3(self.acc_lpf, T::from_acc),
            const { Value::saturating_int(4) },
        ) {
            if let Some((a, _)) = accel {
                self.acc_lpf = map3(a, T::to_acc);
            }
        }
        let slow = map3(self.lpf, T::from_acc);
        // The bias rounded once: it moves below only at rest.
        let bias = self.bias();
        let dev = sub3(slow, bias);
        let lim = self.rest_rate.get();
        let [d0, d1, d2] = dev;
        let [s0, s1, s2] = slow;
        // At rest when the low-passed gyro is near the bias estimate, or near zero itself:
        // the second test lets a wrong estimate (say, after hostile input drove it to its
        // clamp) be learnt again at rest, where the first alone would never see rest.
        let near_bias = d0.abs_s() < lim && d1.abs_s() < lim && d2.abs_s() < lim;
        let near_zero = s0.abs_s() < lim && s1.abs_s() < lim && s2.abs_s() < lim;
        let still = steady && (near_bias || near_zero);
        self.start_up = self.start_up_q16 < self.start_up_needed_q16;
        if self.start_up {
            self.start_up_q16 = self.start_up_q16.saturating_add(k.dt_q16);
            self.start_up_steps = self.start_up_steps.saturating_add(1);
            // 1/2 from the second step, 1/4 from the fourth, ...: halved at each power of two.
            let n = self.start_up_steps;
            if n >= 2 && n & (n - 1) == 0 {
                self.start_up_w = AccWeight::of(self.start_up_w.coef.half());
            }
        }
        self.still_q16 = if still {
            self.still_q16.saturating_add(k.dt_q16)
        } else {
            0
        };
        self.at_rest = still && self.still_q16 >= self.rest_needed_q16;
        self.tilt_at_rest = still && self.still_q16 >= self.rest_needed_q16 / 2;
        let bias = if self.at_rest {
            let [b0, b1, b2] = self.bias;
            self.bias = [
                T::acc_mul_coef(b0, d0, self.rest_k),
                T::acc_mul_coef(b1, d1, self.rest_k),
                T::acc_mul_coef(b2, d2, self.rest_k),
            ];
            self.clamp();
            self.rest_done_q16 = self.rest_done_q16.saturating_add(k.dt_q16);
            self.bias()
        } else {
            bias
        };
        sub3(gyro, bias)
    }

    #[cfg_attr(target_arch = "avr", inline(never))]
    fn feedback(&mut self, rest: [T; 3], vote: [T; 3], k: &StepCoefs<T>) {
        let rested = self.rest_done_q16 >= self.rest_done_needed_q16;
        let (on, c) = if rested {
            (self.rested_rate.is_some(), self.rested_k)
        } else {
            (self.motion_rate.is_some(), self.motion_k)
        };
        if self.at_rest || !on || self.in_start_up() {
            return;
        }
        // Rest × vote: the rotation (rad, sensor frame) the bias error has added to Rest.
        let [e0, e1, e2] = cross(rest, vote);
        let [b0, b1, b2] = self.bias;
        self.bias = [
            T::acc_mul_coef(b0, e0, c),
            T::acc_mul_coef(b1, e1, c),
            T::acc_mul_coef(b2, e2, c),
        ];
        self.clamp();
        self.motion_done_q16 = self.motion_done_q16.saturating_add(k.dt_q16);
    }

    fn calibrated(&self) -> bool {
        self.rest_done_q16 >= self.rest_done_needed_q16
            || self.motion_done_q16 >= self.motion_done_needed_q16
    }

    fn rest_weight(&self) -> Option<AccWeight<T>> {
        self.tilt.weight(self.tilt_at_rest)
    }

    const STARTS_UP: bool = true;

    fn start_up_weight(&self, k: &StepCoefs<T>) -> Option<AccWeight<T>> {
        if !self.in_start_up() {
            None
        } else if self.start_up_w.coef.max(k.w_acc) == k.w_acc {
            Some(k.weight())
        } else {
            Some(self.start_up_w)
        }
    }

    fn bias(&self) -> [T; 3] {
        map3(self.bias, T::from_acc)
    }

    fn set_bias(&mut self, bias: [T; 3]) {
        self.bias = map3(bias, T::to_acc);
        self.clamp();
    }

    fn reset(&mut self) {
        self.lpf = [T::ACC_ZERO; 3];
        self.acc_lpf = [T::ACC_ZERO; 3];
        self.bias = [T::ACC_ZERO; 3];
        self.still_q16 = 0;
        self.rest_done_q16 = 0;
        self.motion_done_q16 = 0;
        self.at_rest = false;
        self.tilt_at_rest = false;
        self.started = false;
        self.start_up_q16 = 0;
        self.start_up_steps = 0;
        self.start_up = false;
        self.start_up_w = AccWeight::ONE;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixed::types::I16F16;

    /// The start-up weight at each step: `2^−j` from step `2^j` on, the estimator's weight
    /// once that is larger, `None` after the phase (1 s at 64 Hz: 64 steps) and without one;
    /// a reset starts it again.
    fn start_up_schedule<T: Scalar>() {
        let c = |x: f64| Coef::<T>::from_f64(x).unwrap();
        let k = StepCoefs::<T>::new(c(1.0 / 64.0), c(0.02));
        let moving = [T::ONE.half(), T::ZERO, T::ZERO];
        let accel = Some(([T::ZERO, T::ZERO, T::ONE], T::ONE));
        let settings = BiasTracking {
            start_up_s: Some(1.0),
            ..BiasTracking::DEFAULT
        };
        let mut b = BiasTracker::<T>::new(settings).unwrap();
        b.retime(&k);
        assert_eq!(b.start_up_weight(&k), None);
        for round in 0..2 {
            for n in 1..=70u32 {
                b.correct(moving, accel, &k);
                let want = match n {
                    1 => Some(AccWeight::ONE),
                    2..=31 => Some(AccWeight::of(c(1.0 / (1u32 << n.ilog2()) as f64))),
                    32..=63 => Some(AccWeight::of(c(1.0 / 32.0))),
                    64 => Some(k.weight()),
                    _ => None,
                };
                assert_eq!(b.start_up_weight(&k), want, "round {round}, step {n}");
                assert_eq!(b.in_start_up(), n <= 64);
            }
            b.reset();
        }
        let mut off = BiasTracker::<T>::new(BiasTracking {
            start_up_s: None,
            ..settings
        })
        .unwrap();
        off.retime(&k);
        off.correct(moving, accel, &k);
        assert_eq!(off.start_up_weight(&k), None);
    }

    #[test]
    fn start_up_schedule_f64() {
        start_up_schedule::<f64>();
    }

    #[test]
    fn start_up_schedule_i16f16() {
        start_up_schedule::<I16F16>();
    }
}
