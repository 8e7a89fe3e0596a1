//! The accelerometer low-pass in a frame turned with the gyro: gravity stays put there while
//! linear accelerations average out.

use super::AccelFilter;
use crate::error::ConfigError;
use crate::estimator::{turn, within, StepCoefs, Turn};
use crate::qmath::copy3_avr;
use crate::scalar::{map3, AccCoef, Coef, Scalar, Value};

/// Low-passes the accelerometer with a time constant, in a frame turned with the gyro, and
/// votes for the filtered direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelLowPass<T: Scalar> {
    /// `1/τ`, per second, and the step fraction `min(T/τ, 1)`.
    rate: Coef<T>,
    k: AccCoef<T>,
    state: [T::Acc; 3],
}

impl<T: Scalar> AccelLowPass<T> {
    /// A low-pass of time constant `tau_s`, s (finite, > 0).
    pub const fn new(tau_s: f64) -> Result<Self, ConfigError> {
        match rate_of(tau_s) {
            Ok(rate) => Ok(AccelLowPass {
                rate,
                k: AccCoef::ZERO,
                state: [T::ACC_ZERO, T::ACC_ZERO, T::ACC_ONE],
            }),
            Err(e) => Err(e),
        }
    }
}

/// `1/τ`, per second, of a low-pass time constant `tau_s`, s (finite, > 0).
pub(super) const fn rate_of<T: Scalar>(tau_s: f64) -> Result<Coef<T>, ConfigError> {
    if !(tau_s.is_finite() && tau_s > 0.0) {
        return Err(ConfigError::TimeConstant);
    }
    match Coef::from_f64(1.0 / tau_s) {
        Some(rate) => Ok(rate),
        None => Err(ConfigError::NotRepresentable),
    }
}

/// The largest component a filtered accelerometer vector keeps, g (a sustained 4 g is not
/// gravity plus a slow acceleration).
const LIMIT_G: i32 = 4;

/// The filtered vector `lpf` (g) as the format, restarted where it has lost its meaning: the
/// second-order turn lengthens it by about |ω·T|⁴/8 per step, and a float can overflow, so a
/// vector with a component beyond `limit` (g: [`LIMIT_G`], or not finite) restarts from the
/// sample `accel` (or from `rest`, `Rest(n−1)`, when there is no valid sample).
#[inline(always)]
pub(super) fn restart_if_lost<T: Scalar>(
    lpf: &mut [T::Acc; 3],
    rest: [T; 3],
    accel: [T; 3],
    unit: Option<[T; 3]>,
    limit: Value<T>,
) -> [T; 3] {
    let mut now = map3(*lpf, T::from_acc);
    if !within(now, limit) {
        now = match unit {
            Some(_) if within(accel, limit) => accel,
            _ => rest,
        };
        *lpf = map3(now, T::to_acc);
    }
    now
}

impl<T: Scalar> AccelFilter<T> for AccelLowPass<T> {
    fn turns(&self) -> bool {
        true
    }
    fn retime(&mut self, k: &StepCoefs<T>) {
        self.k = self.rate.step_fraction(k.dt).for_acc();
    }
    fn reset(&mut self, accel: [T; 3]) {
        self.state = map3(accel, T::to_acc);
    }
    #[cfg_attr(target_arch = "avr", inline(never), optimize(speed))]
    fn vote(
        &mut self,
        rest: [T; 3],
        accel: [T; 3],
        unit: Option<[T; 3]>,
        usable: bool,
        w: Option<&Turn<T>>,
        k: &StepCoefs<T>,
    ) -> Option<[T; 3]> {
        // The state copied component-wise on AVR (a 24-byte `memcpy` call otherwise in
        // the 32-bit formats: the I16F16 `Config::rotation()` step measured 981 cycles
        // more with the two calls).
        let mut lpf = copy3_avr(&self.state);
        if let Some(w) = w {
            lpf = turn(lpf, map3(lpf, T::from_acc), w, k.two_dt, k.acc_dt());
        }
        let limit = const { Value::saturating_int(LIMIT_G) };
        let now = restart_if_lost(&mut lpf, rest, accel, unit, limit);
        let vote = if usable {
            let [n0, n1, n2] = now;
            let [a0, a1, a2] = accel;
            let [l0, l1, l2] = lpf;
            lpf = [
                T::acc_mul_coef(l0, a0.sub_s(n0), self.k),
                T::acc_mul_coef(l1, a1.sub_s(n1), self.k),
                T::acc_mul_coef(l2, a2.sub_s(n2), self.k),
            ];
            match T::normalize3(map3(lpf, T::from_acc)) {
                Some((u, _)) => Some(copy3_avr(&u)),
                None => None,
            }
        } else {
            None
        };
        self.state = copy3_avr(&lpf);
        vote
    }
}
