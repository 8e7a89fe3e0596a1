//! Gyro zero-rate (bias) estimation: a start-up calibration with the device held still (the
//! article's advice) and, optionally, an online update while at rest.

use super::GyroStage;
use crate::error::ConfigError;
use crate::estimator::{sub3, AccWeight, StepCoefs};
use crate::scalar::{map3, AccCoef, Coef, Scalar, Value};

/// The settings of [`BiasEstimator`], in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroBias {
    /// Length of the start-up calibration, s (≥ 0): for this long after the first
    /// sample the bias follows the gyro with a time constant of a quarter of it,
    /// whenever the rest detector agrees.
    pub startup_s: f64,
    /// Time constant of the online update while at rest, s (`None`: start-up only).
    pub online_tau_s: Option<f64>,
    /// Rest detector: every `|ω − bias|` below this, rad/s.
    pub still_rate_rad_s: f64,
    /// Rest detector: `||Racc| − 1|` below this, g.
    pub still_accel_g: f64,
    /// Rest detector: both conditions held for this long, s (online update only).
    pub still_time_s: f64,
    /// Time constant of the tilt correction while the rest detector has held for
    /// `still_time_s`, s (> 0; `None`: the estimator's weight at rest too). At rest the
    /// accelerometer measures gravity alone: the estimator's accelerometer weight is raised to
    /// `T/τ` (when larger), its low-pass is bypassed and the acceleration gates let the sample
    /// in, so a state that hostile input or a long motion left far off comes back in a
    /// fraction of a second once the device is still.
    pub tilt_tau_at_rest_s: Option<f64>,
}

impl GyroBias {
    /// 1 s start-up, online with τ = 20 s after 0.5 s at rest, rest below
    /// 0.05 rad/s (2.9 deg/s) and 0.05 g, the tilt at rest with τ = 0.05 s.
    pub const DEFAULT: GyroBias = GyroBias {
        startup_s: 1.0,
        online_tau_s: Some(20.0),
        still_rate_rad_s: 0.05,
        still_accel_g: 0.05,
        still_time_s: 0.5,
        tilt_tau_at_rest_s: Some(TILT_TAU_AT_REST_S),
    };
}

impl Default for GyroBias {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The default time constant of the tilt correction at rest, s: at most 1° of tilt from a
/// bias error of 0.2 rad/s (`0.2 · 0.05 = 0.01 rad`), and the accelerometer's white noise
/// averaged over about 0.1 s.
pub(crate) const TILT_TAU_AT_REST_S: f64 = 0.05;

/// The tilt correction at rest of a bias stage: `1/τ_rest` per second, and the
/// accelerometer weight of the current time step (`min(T/τ_rest, 1)`, or the estimator's own
/// when larger), formed when the step changes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TiltAtRest<T: Scalar> {
    rate: Option<Coef<T>>,
    weight: AccWeight<T>,
}

impl<T: Scalar> TiltAtRest<T> {
    /// From the setting (`None`: off); `invalid` when the time constant is not finite and
    /// > 0, [`ConfigError::NotRepresentable`] when its rate does not fit `T`.
    pub(crate) const fn new(tau_s: Option<f64>, invalid: ConfigError) -> Result<Self, ConfigError> {
        let rate = match tau_s {
            None => None,
            Some(t) if t.is_finite() && t > 0.0 => match Coef::from_f64(1.0 / t) {
                Some(c) => Some(c),
                None => return Err(ConfigError::NotRepresentable),
            },
            Some(_) => return Err(invalid),
        };
        Ok(TiltAtRest {
            rate,
            weight: AccWeight::ZERO,
        })
    }

    /// Follows a new time step.
    #[inline]
    pub(crate) fn retime(&mut self, k: &StepCoefs<T>) {
        if let Some(r) = self.rate {
            self.weight = AccWeight::of(r.step_fraction(k.dt).max(k.w_acc));
        }
    }

    /// The weight of this step when the stage's rest detector holds (`at_rest`) and the
    /// correction is on: [`GyroStage::rest_weight`].
    #[inline]
    pub(crate) fn weight(&self, at_rest: bool) -> Option<AccWeight<T>> {
        match self.rate {
            Some(_) if at_rest => Some(self.weight),
            _ => None,
        }
    }
}

/// Seconds as unsigned Q16.16 (time counters), saturating.
pub(crate) const fn q16(seconds: f64) -> u32 {
    let x = seconds * 65536.0;
    if x >= u32::MAX as f64 {
        u32::MAX
    } else {
        (x + 0.5) as u32
    }
}

/// The gyro-bias stage: its settings as coefficients, and the estimate.
///
/// Calibrated ([`GyroStage::calibrated`], `Output::bias_calibrated`) once the start-up
/// calibration has updated the bias, the device still, for three quarters of `startup_s`
/// (three of its time constants), or the online update has run for three of its time
/// constants; a reset forgets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasEstimator<T: Scalar> {
    still_rate: Value<T>,
    still_accel: Value<T>,
    /// Start-up and still times, Q16.16 s.
    startup_q16: u32,
    still_needed_q16: u32,
    /// Update rates per second (`1/τ`), and the step fractions `min(T/τ, 1)`.
    startup_rate: Coef<T>,
    online_rate: Option<Coef<T>>,
    startup_k: AccCoef<T>,
    online_k: AccCoef<T>,
    tilt: TiltAtRest<T>,
    /// The rest detector has held for `still_time_s`.
    at_rest: bool,
    bias: [T::Acc; 3],
    elapsed_q16: u32,
    still_q16: u32,
    /// Time the start-up and the online updates have run, and what calibrates, Q16.16 s.
    startup_done_q16: u32,
    online_done_q16: u32,
    startup_needed_q16: u32,
    online_needed_q16: u32,
}

impl<T: Scalar> BiasEstimator<T> {
    /// The stage with settings `s`: an error when a time is negative or not finite, a
    /// threshold is not > 0, or a value does not fit `T`.
    pub const fn new(s: GyroBias) -> Result<Self, ConfigError> {
        let online_ok = match s.online_tau_s {
            None => true,
            Some(t) => t.is_finite() && t > 0.0,
        };
        let tilt = match TiltAtRest::new(s.tilt_tau_at_rest_s, ConfigError::GyroBias) {
            Ok(t) => t,
            Err(e) => return Err(e),
        };
        let ok = s.startup_s.is_finite()
            && s.startup_s >= 0.0
            && online_ok
            && s.still_rate_rad_s.is_finite()
            && s.still_rate_rad_s > 0.0
            && s.still_accel_g.is_finite()
            && s.still_accel_g > 0.0
            && s.still_time_s.is_finite()
            && s.still_time_s >= 0.0;
        if !ok {
            return Err(ConfigError::GyroBias);
        }
        // −0.0 is accepted as 0 (no start-up phase).
        let startup_rate = if s.startup_s > 0.0 {
            match Coef::from_f64(4.0 / s.startup_s) {
                Some(c) => c,
                None => return Err(ConfigError::NotRepresentable),
            }
        } else {
            Coef::ZERO
        };
        let online_rate = match s.online_tau_s {
            Some(t) => match Coef::from_f64(1.0 / t) {
                Some(c) => Some(c),
                None => return Err(ConfigError::NotRepresentable),
            },
            None => None,
        };
        match (
            Value::from_f64(s.still_rate_rad_s),
            Value::from_f64(s.still_accel_g),
        ) {
            (Some(still_rate), Some(still_accel)) => Ok(BiasEstimator {
                still_rate,
                still_accel,
                startup_q16: q16(s.startup_s),
                still_needed_q16: q16(s.still_time_s),
                startup_rate,
                online_rate,
                startup_k: AccCoef::ZERO,
                online_k: AccCoef::ZERO,
                tilt,
                at_rest: false,
                bias: [T::ACC_ZERO; 3],
                elapsed_q16: 0,
                still_q16: 0,
                startup_done_q16: 0,
                online_done_q16: 0,
                startup_needed_q16: if s.startup_s > 0.0 {
                    q16(0.75 * s.startup_s)
                } else {
                    u32::MAX
                },
                online_needed_q16: match s.online_tau_s {
                    Some(t) => q16(3.0 * t),
                    None => u32::MAX,
                },
            }),
            _ => Err(ConfigError::NotRepresentable),
        }
    }
}

impl<T: Scalar> GyroStage<T> for BiasEstimator<T> {
    fn retime(&mut self, k: &StepCoefs<T>) {
        self.startup_k = self.startup_rate.step_fraction(k.dt).for_acc();
        self.online_k = match self.online_rate {
            Some(r) => r.step_fraction(k.dt).for_acc(),
            None => AccCoef::ZERO,
        };
        self.tilt.retime(k);
    }

    fn correct(&mut self, gyro: [T; 3], accel: Option<([T; 3], T)>, k: &StepCoefs<T>) -> [T; 3] {
        let dev = sub3(gyro, self.bias());
        let lim = self.still_rate.get();
        let [d0, d1, d2] = dev;
        let still = d0.abs_s() < lim
            && d1.abs_s() < lim
            && d2.abs_s() < lim
            && match accel {
                Some((_, n)) => n.sub_s(T::ONE).abs_s() < self.still_accel.get(),
                None => false,
            };
        self.still_q16 = if still {
            self.still_q16.saturating_add(k.dt_q16)
        } else {
            0
        };
        self.at_rest = still && self.still_q16 >= self.still_needed_q16;
        let in_startup = self.elapsed_q16 < self.startup_q16;
        self.elapsed_q16 = self.elapsed_q16.saturating_add(k.dt_q16);
        let step = if in_startup {
            Some(self.startup_k)
        } else if self.online_rate.is_some() && self.still_q16 >= self.still_needed_q16 {
            Some(self.online_k)
        } else {
            None
        };
        if let (Some(c), true) = (step, still) {
            if in_startup {
                self.startup_done_q16 = self.startup_done_q16.saturating_add(k.dt_q16);
            } else {
                self.online_done_q16 = self.online_done_q16.saturating_add(k.dt_q16);
            }
            let [b0, b1, b2] = self.bias;
            self.bias = [
                T::acc_mul_coef(b0, d0, c),
                T::acc_mul_coef(b1, d1, c),
                T::acc_mul_coef(b2, d2, c),
            ];
        }
        sub3(gyro, self.bias())
    }

    fn bias(&self) -> [T; 3] {
        map3(self.bias, T::from_acc)
    }

    fn set_bias(&mut self, bias: [T; 3]) {
        self.bias = map3(bias, T::to_acc);
    }

    fn reset(&mut self) {
        self.bias = [T::ACC_ZERO; 3];
        self.elapsed_q16 = 0;
        self.still_q16 = 0;
        self.at_rest = false;
        self.startup_done_q16 = 0;
        self.online_done_q16 = 0;
    }

    fn calibrated(&self) -> bool {
        self.startup_done_q16 >= self.startup_needed_q16
            || self.online_done_q16 >= self.online_needed_q16
    }

    fn rest_weight(&self) -> Option<AccWeight<T>> {
        self.tilt.weight(self.at_rest)
    }
}
