//! Acceleration rejection with recovery: leave out an accelerometer sample that disagrees with
//! the gyro-predicted gravity direction, but never for long (as Fusion's
//! `recoveryTriggerPeriod`), so that a miscalibrated accelerometer costs accuracy, not the
//! whole state.

use super::bias::q16;
use super::{Gate, Screen, Verdict};
use crate::error::ConfigError;
use crate::estimator::{cross, dot};
use crate::scalar::{map3, Scalar, Value};

/// The settings of [`AccelRejection`], in physical units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rejection {
    /// Reject a sample whose direction is more than this from the gyro-predicted gravity
    /// direction (`Rest(n−1)` turned by the step's rates), degrees, in `(0, 90]`.
    pub max_angle_deg: f64,
    /// Also reject a sample where `||Racc| − 1|` exceeds this, g (`None`: no magnitude test).
    pub max_norm_error_g: Option<f64>,
    /// Recovery period, s (> 0): a clock runs up while samples are rejected and down nine
    /// times as fast while they are accepted; when it reaches this period, the gate lets
    /// every sample in (recovery) until the clock is back at zero.
    pub recovery_s: f64,
}

impl Rejection {
    /// 10 degrees (Fusion's default), a magnitude test of 0.25 g, recovery after 5 s.
    pub const DEFAULT: Rejection = Rejection {
        max_angle_deg: 10.0,
        max_norm_error_g: Some(0.25),
        recovery_s: 5.0,
    };
}

impl Default for Rejection {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `cos x` for `|x| ≤ π/2` by its Taylor series to `x^12` (error below `1e-9`), in a
/// `const fn`.
const fn cos_const(x: f64) -> f64 {
    let x2 = x * x;
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut n = 1;
    while n <= 6 {
        term = -term * x2 / ((2 * n - 1) as f64 * (2 * n) as f64);
        sum += term;
        n += 1;
    }
    sum
}

/// The acceleration-rejection gate: its thresholds and its recovery clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelRejection<T: Scalar> {
    /// `cos(max_angle)`.
    min_cos: Value<T>,
    max_norm_error: Option<Value<T>>,
    recovery_q16: u32,
    trigger_q16: u32,
    recovering: bool,
}

impl<T: Scalar> AccelRejection<T> {
    /// The gate with settings `s`: [`ConfigError::AccelGate`] when a setting is out of its
    /// range, [`ConfigError::NotRepresentable`] when a value does not fit `T`.
    pub const fn new(s: Rejection) -> Result<Self, ConfigError> {
        let norm_ok = match s.max_norm_error_g {
            Some(g) => g.is_finite() && g > 0.0,
            None => true,
        };
        if !(s.max_angle_deg.is_finite()
            && s.max_angle_deg > 0.0
            && s.max_angle_deg <= 90.0
            && norm_ok
            && s.recovery_s.is_finite()
            && s.recovery_s > 0.0)
        {
            return Err(ConfigError::AccelGate);
        }
        let min_cos = cos_const(s.max_angle_deg * (core::f64::consts::PI / 180.0));
        let max_norm_error = match s.max_norm_error_g {
            Some(g) => match Value::from_f64(g) {
                Some(v) => Some(v),
                None => return Err(ConfigError::NotRepresentable),
            },
            None => None,
        };
        match Value::from_f64(min_cos) {
            Some(min_cos) => Ok(AccelRejection {
                min_cos,
                max_norm_error,
                recovery_q16: q16(s.recovery_s),
                trigger_q16: 0,
                recovering: false,
            }),
            None => Err(ConfigError::NotRepresentable),
        }
    }

    /// Whether the gate is in recovery.
    pub fn recovering(&self) -> bool {
        self.recovering
    }
}

impl<T: Scalar> Gate<T> for AccelRejection<T> {
    fn rejects(&self, accel_norm: T) -> bool {
        match self.max_norm_error {
            Some(m) => accel_norm.sub_s(T::ONE).abs_s() > m.get(),
            None => false,
        }
    }

    fn screen(&mut self, s: &Screen<'_, T>) -> Verdict {
        // At rest the accelerometer measures gravity alone: it is let in. Otherwise it is
        // compared with the gyro-predicted gravity direction, to first order R + R×(ω·T);
        // `<` is false for NaN (floats): a NaN vector cannot reach this gate.
        let disagrees = !s.at_rest && {
            let predicted = match s.rates {
                Some(w) => {
                    let d = map3(w, |x| x.mul_coef(s.k.dt));
                    let [c0, c1, c2] = cross(s.rest, d);
                    let [r0, r1, r2] = s.rest;
                    [r0.add_s(c0), r1.add_s(c1), r2.add_s(c2)]
                }
                None => s.rest,
            };
            dot(s.unit, predicted) < self.min_cos.get() || self.rejects(s.accel_norm)
        };
        let dt = s.k.dt_q16;
        if disagrees {
            self.trigger_q16 = self.trigger_q16.saturating_add(dt).min(self.recovery_q16);
            if self.trigger_q16 >= self.recovery_q16 {
                self.recovering = true;
            }
        } else {
            self.trigger_q16 = self.trigger_q16.saturating_sub(dt.saturating_mul(9));
            if self.trigger_q16 == 0 {
                self.recovering = false;
            }
        }
        Verdict {
            rejected: disagrees && !self.recovering,
            recovering: self.recovering,
        }
    }

    fn reset(&mut self) {
        self.trigger_q16 = 0;
        self.recovering = false;
    }
}
