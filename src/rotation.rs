//! The rotation mode, beyond the article: the gravity vector turned by all three gyro axes
//! to second order, trig-free and division-free, inside the article's weighted average.

use crate::estimator::{blend, dot, turn, Mode, StepCoefs, Turn};
use crate::scalar::{Coef, Format, Scalar, Value};

/// The rotation mode: `Rest(n) = normalize(Rgyro + wa·(Racc − Rest(n−1)))` with
/// `Rgyro = R + R×d + ½(R×d)×d`, the turn of `R = Rest(n−1)` by `d = ω·T` to second order
/// (from `dR/dt = −ω × R`). `Rest` is held with guard bits, so increments below an LSB are
/// kept; its length is pulled back to 1 by Newton steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation<T: Scalar> {
    /// `Rest` with guard bits.
    rest_acc: [T::Acc; 3],
    /// Largest `| |R|² − 1 |` that two Newton steps bring below an LSB
    /// (`2^-(F/4 + 2)`, fixed point only; floats always normalize exactly).
    newton_limit: Option<Value<T>>,
}

impl<T: Scalar> Rotation<T> {
    /// The mode (it has no settings of its own: the weight is the estimator's).
    pub const fn new() -> Self {
        let newton_limit = match T::FORMAT {
            Format::Fixed { frac, .. } => Value::from_f64(crate::scalar::pow2(-((frac / 4 + 2) as i32))),
            Format::F32 | Format::F64 => None,
        };
        Rotation {
            rest_acc: [T::ACC_ZERO, T::ACC_ZERO, T::ACC_ONE],
            newton_limit,
        }
    }

    fn set(&mut self, rest: &mut [T; 3], unit: [T; 3]) {
        *rest = unit;
        self.rest_acc = unit.map(T::to_acc);
    }
}

impl<T: Scalar> Default for Rotation<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// `−1/2` as a coefficient (the Newton step).
const fn minus_half<T: Scalar>() -> Coef<T> {
    match Coef::from_f64(-0.5) {
        Some(c) => c,
        None => Coef::ZERO, // unreachable: −0.5 fits every coefficient
    }
}

impl<T: Scalar> Mode<T> for Rotation<T> {
    #[inline]
    fn turns(&self) -> bool {
        true
    }
    fn reset(&mut self, rest: [T; 3]) {
        self.rest_acc = rest.map(T::to_acc);
    }
    fn step(
        &mut self,
        rest: &mut [T; 3],
        _: Option<[T; 3]>,
        w: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) -> bool {
        let Some(w) = w else {
            // The gyro reading was rejected: Rgyro = Rest(n−1).
            let prev = *rest;
            blend(rest, vote, prev, k);
            self.rest_acc = rest.map(T::to_acc);
            return false;
        };
        let r = *rest;
        // `rest` is the accumulator rounded (reset and the Newton steps below keep them so).
        // The whole turn, then the accelerometer's correction: without a vote the
        // estimate turns with the gyro by the full measured angle.
        let mut acc = turn(self.rest_acc, r, w, k.two_dt, k.dt);
        if let Some([a0, a1, a2]) = vote {
            let [r0, r1, r2] = r;
            let [c0, c1, c2] = acc;
            acc = [
                T::acc_mul_coef(c0, a0.sub_s(r0), k.w_acc),
                T::acc_mul_coef(c1, a1.sub_s(r1), k.w_acc),
                T::acc_mul_coef(c2, a2.sub_s(r2), k.w_acc),
            ];
        }
        // Back to unit length. Near 1 (the usual case), two Newton steps on the
        // accumulator, R ← R − R·(|R|² − 1)/2, which leave |R| − 1 below an LSB;
        // otherwise (and always for floats) an exact normalization.
        let mut now = acc.map(T::from_acc);
        let mut len_err = dot(now, now).sub_s(T::ONE);
        let half = const { minus_half::<T>() };
        match self.newton_limit {
            Some(limit) if len_err.abs_s() <= limit.get() => {
                for _ in 0..2 {
                    let [c0, c1, c2] = acc;
                    let [n0, n1, n2] = now;
                    acc = [
                        T::acc_mul_coef(c0, n0.mul_s(len_err), half),
                        T::acc_mul_coef(c1, n1.mul_s(len_err), half),
                        T::acc_mul_coef(c2, n2.mul_s(len_err), half),
                    ];
                    now = acc.map(T::from_acc);
                    len_err = dot(now, now).sub_s(T::ONE);
                }
                *rest = now;
                self.rest_acc = acc;
            }
            _ => match T::normalize3(now) {
                Some((unit, _)) => self.set(rest, unit),
                None => self.rest_acc = rest.map(T::to_acc),
            },
        }
        false
    }
}
