//! The accelerometer low-pass in the gyro-turned frame, corrected toward the estimate: with
//! the estimator's weighted average it makes one second-order low-pass of the accelerometer's
//! direction.

use super::lowpass::{rate_of, restart_if_lost};
use super::AccelFilter;
use crate::error::ConfigError;
use crate::estimator::{turn, StepCoefs, Turn};
use crate::qmath::copy3_avr;
use crate::scalar::{map3, AccCoef, Coef, Scalar, Value};

/// The largest component the filtered vector keeps, g. Its length follows `|Racc|` (about
/// 1 g); beyond 2 g it has lost its meaning (a mode that did not follow the vote let the
/// correction wind it up), and it restarts from the sample. Below the ±4 formats' range, so
/// that it is never held at their saturation.
const LIMIT_G: i32 = 2;

/// Low-passes the accelerometer in a frame turned with the gyro, as [`AccelLowPass`]
/// does, but pulls its state `L` toward the sample by the sample's disagreement with the
/// estimate instead of with `L` itself:
///
/// `L ← L + (T/τ_l)·(Racc − |L|·Rest)`, and the vote is `L/|L|`.
///
/// With the estimator's `Rest ← Rest + (T/τ)·(vote − Rest)` (a [`Weight::TimeConstant`]
/// `τ`) the estimate follows the accelerometer's direction as one second-order low-pass, of
/// natural frequency `ω₀ = 1/√(τ·τ_l)` and damping `ζ = ½·√(τ_l/τ)` (for small angles and
/// `|Racc| ≈ 1 g`), where [`AccelLowPass`] makes two first-order ones in a row. A steady
/// drift of `ε` rad/s (an uncorrected gyro bias) leaves the estimate `ε·τ_l` behind instead
/// of `ε·(τ + τ_l)`.
///
/// Each sample corrects `L` one step later, when `Rest` of its step is known (in the frame of
/// that step, before the next turn): no second turn per step.
///
/// [`AccelLowPass`]: crate::AccelLowPass
/// [`Weight::TimeConstant`]: crate::Weight::TimeConstant
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelLowPass2<T: Scalar> {
    /// `1/τ_l`, per second, and the step fraction `min(T/τ_l, 1)`.
    rate: Coef<T>,
    k: AccCoef<T>,
    /// `L`, g, sensor frame.
    state: [T::Acc; 3],
    /// The last usable sample, g, and `|L|` of its step, for the correction of the next step.
    pending: Option<([T; 3], T)>,
}

impl<T: Scalar> AccelLowPass2<T> {
    /// The filter with the time constant `tau_s` (`τ_l`), s (finite, > 0).
    pub const fn new(tau_s: f64) -> Result<Self, ConfigError> {
        match rate_of(tau_s) {
            Ok(rate) => Ok(AccelLowPass2 {
                rate,
                k: AccCoef::ZERO,
                state: [T::ACC_ZERO, T::ACC_ZERO, T::ACC_ONE],
                pending: None,
            }),
            Err(e) => Err(e),
        }
    }
}

impl<T: Scalar> AccelFilter<T> for AccelLowPass2<T> {
    fn turns(&self) -> bool {
        true
    }
    fn retime(&mut self, k: &StepCoefs<T>) {
        self.k = self.rate.step_fraction(k.dt).for_acc();
    }
    fn reset(&mut self, accel: [T; 3]) {
        self.state = map3(accel, T::to_acc);
        self.pending = None;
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
        let mut lpf = copy3_avr(&self.state);
        // The previous sample's correction, in the previous step's frame: `rest` is its
        // `Rest`, and `L` is not turned yet.
        if let Some(([p0, p1, p2], norm)) = self.pending {
            let [r0, r1, r2] = rest;
            let [l0, l1, l2] = lpf;
            lpf = [
                T::acc_mul_coef(l0, p0.sub_s(norm.mul_s(r0)), self.k),
                T::acc_mul_coef(l1, p1.sub_s(norm.mul_s(r1)), self.k),
                T::acc_mul_coef(l2, p2.sub_s(norm.mul_s(r2)), self.k),
            ];
        }
        if let Some(w) = w {
            lpf = turn(lpf, map3(lpf, T::from_acc), w, k.two_dt, k.acc_dt());
        }
        let limit = const { Value::saturating_int(LIMIT_G) };
        let now = restart_if_lost(&mut lpf, rest, accel, unit, limit);
        self.state = copy3_avr(&lpf);
        self.pending = None;
        if !usable {
            return None;
        }
        match T::normalize3(now) {
            Some((u, norm)) => {
                self.pending = Some((copy3_avr(&accel), norm));
                Some(copy3_avr(&u))
            }
            None => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fixed::types::I3F13;

    /// In a ±4 format a state saturated at a corner restarts from the sample at the next
    /// vote, whatever `Rest` is: held there, the correction by `|L|·Rest` of a `Rest` far
    /// from the corner (a mode that does not follow the vote) pushed it further out.
    #[test]
    fn a_saturated_state_restarts_from_the_sample() {
        type T = I3F13;
        let q = |v: [f64; 3]| v.map(T::saturating_from_num);
        let mut lpf = AccelLowPass2::<T>::new(0.26).unwrap();
        let dt = crate::TimeStep::<T>::from_hz(285).unwrap().coef();
        let k = StepCoefs::new(dt, Coef::ZERO);
        lpf.retime(&k);
        lpf.reset(q([-9.0, -9.0, 9.0])); // saturated: (−4, −4, 4) g
        let rest = q([0.338, 0.815, -0.47]);
        let sample = q([0.613, 0.784, -0.121]);
        for _ in 0..3 {
            let vote = lpf
                .vote(rest, sample, Some(sample), true, None, &k)
                .unwrap();
            let [v, s] = [vote, sample].map(|x| x.map(|c| c.to_num::<f64>()));
            let dot = v[0] * s[0] + v[1] * s[1] + v[2] * s[2];
            assert!(dot > 0.999, "vote {v:?}");
        }
    }
}
