//! The rotation mode, beyond the article: the gravity vector turned by all three gyro axes
//! to second order, trig-free and division-free, inside the article's weighted average.
//!
//! ```
//! use inclino::{Estimator, Rotation, TimeStep, Weight};
//!
//! // τ = 0.5 s: the weight follows the time step.
//! let mut est = Estimator::<f32, Rotation<f32>>::new(Rotation::new(), Weight::TimeConstant(0.5))?;
//! let dt = TimeStep::from_hz(200)?;
//! est.update([0.0, 0.0, 1.0], [0.0; 3], dt); // g, rad/s
//! // A turn about z leaves "up" where it is.
//! let out = est.update([0.0, 0.0, 1.0], [0.0, 0.0, 3.0], dt);
//! assert!((out.rest[2] - 1.0).abs() < 1e-6);
//! # Ok::<(), inclino::ConfigError>(())
//! ```

use crate::estimator::{turn, Mode, StepCoefs, Turn, UnitAcc};
use crate::scalar::{map3, Scalar};

/// The rotation mode: `Rest(n) = normalize(Rgyro + wa·(Racc − Rest(n−1)))` with
/// `Rgyro = R + R×d + ½(R×d)×d`, the turn of `R = Rest(n−1)` by `d = ω·T` to second order
/// (from `dR/dt = −ω × R`). `Rest` is held with guard bits, so increments below an LSB are
/// kept; its length is pulled back to 1 by Newton steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation<T: Scalar> {
    unit: UnitAcc<T>,
}

impl<T: Scalar> Rotation<T> {
    /// The mode (it has no settings of its own: the weight is the estimator's).
    pub const fn new() -> Self {
        Rotation {
            unit: UnitAcc::new(),
        }
    }
}

impl<T: Scalar> Default for Rotation<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Scalar> Mode<T> for Rotation<T> {
    #[inline]
    fn turns(&self) -> bool {
        true
    }
    fn reset(&mut self, rest: [T; 3]) {
        self.unit.set(rest);
    }
    fn step(
        &mut self,
        rest: &mut [T; 3],
        _: Option<[T; 3]>,
        w: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) -> bool {
        let r = *rest;
        // The gyro reading was rejected: Rgyro = Rest(n−1), with its guard bits (as in the
        // article's mode).
        let Some(w) = w else {
            let mut acc = self.unit.acc;
            if let Some(a) = vote {
                acc = UnitAcc::correct(acc, a, r, k.w_acc);
            }
            *rest = self.unit.settle(acc, r);
            return false;
        };
        // `rest` is the accumulator rounded. The whole turn, Rgyro, then the
        // accelerometer's correction toward the vote from Rgyro: `wg·Rgyro + wa·Racc`, the
        // article's weighted average; without a vote the estimate turns by the full
        // measured angle.
        let mut acc = turn(self.unit.acc, r, w, k.two_dt, k.dt);
        if let Some(a) = vote {
            acc = UnitAcc::correct(acc, a, map3(acc, T::from_acc), k.w_acc);
        }
        *rest = self.unit.settle(acc, r);
        false
    }
}
