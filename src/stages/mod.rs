//! Optional stages of the estimator, each a type parameter of
//! [`Estimator`](crate::Estimator): `()` when off (zero-sized, nothing linked),
//! the stage's type when on, `Option<Stage>` when host code chooses at run time.
//!
//! * [`GyroStage`]: the gyro bias ([`BiasEstimator`]);
//! * [`Integration`]: the integration rule ([`Trapezoid`]);
//! * [`Gate`]: acceleration gating ([`AccelGate`]);
//! * [`AccelFilter`]: the accelerometer low-pass in the gyro-turned frame ([`AccelLowPass`]).
//!
//! ```
//! use inclino::{AccelGate, Estimator, Rotation, TimeStep, Trapezoid, Weight};
//!
//! // The rotation mode with the trapezoid rule and a gate at ±0.2 g around 1 g.
//! let mut est = Estimator::<f64, _>::new(Rotation::new(), Weight::TimeConstant(1.0))?
//!     .with_integration(Trapezoid::new())
//!     .with_gate(AccelGate::new(0.2)?);
//! let dt = TimeStep::from_hz(100)?;
//! est.update([0.0, 0.0, 1.0], [0.0; 3], dt);
//! let out = est.update([0.0, 0.0, 1.5], [0.0; 3], dt); // 1.5 g: gated out
//! assert!(out.accel_gated);
//! # Ok::<(), inclino::ConfigError>(())
//! ```

mod bias;
mod gate;
mod lowpass;
mod trapezoid;

pub use bias::{BiasEstimator, GyroBias};
pub use gate::AccelGate;
pub use lowpass::AccelLowPass;
pub use trapezoid::Trapezoid;

use crate::estimator::{StepCoefs, Turn};
use crate::scalar::Scalar;

/// A stage on the gyro reading before it is integrated: the bias estimate.
pub trait GyroStage<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// Follows a new time step.
    fn retime(&mut self, k: &StepCoefs<T>);
    /// Tracks the bias on a finite reading `gyro` (rad/s) and returns it corrected;
    /// `accel_norm` is `|Racc|`, g, when the accelerometer sample was valid.
    fn correct(&mut self, gyro: [T; 3], accel_norm: Option<T>, k: &StepCoefs<T>) -> [T; 3];
    /// The bias estimate, rad/s.
    fn bias(&self) -> [T; 3];
    /// Sets the bias estimate, rad/s.
    fn set_bias(&mut self, bias: [T; 3]);
    /// Forgets the estimate and restarts the start-up calibration.
    fn reset(&mut self);
}

/// How the rates of a step are formed from the readings.
pub trait Integration<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// The rates to integrate over this step from the (finite, corrected) reading, rad/s.
    fn rates(&mut self, gyro: [T; 3]) -> [T; 3];
    /// Sets the previous reading, rad/s.
    fn reset(&mut self, gyro: [T; 3]);
}

/// Whether a valid accelerometer sample is used in this step.
pub trait Gate<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// `true` to leave out a sample of magnitude `accel_norm`, g.
    fn rejects(&self, accel_norm: T) -> bool;
}

/// The accelerometer's vote: the sample itself, or a filtered direction.
pub trait AccelFilter<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// Whether the filter needs the step's [`Turn`].
    fn turns(&self) -> bool;
    /// Follows a new time step.
    fn retime(&mut self, k: &StepCoefs<T>);
    /// Restarts from the reading `accel`, g.
    fn reset(&mut self, accel: [T; 3]);
    /// The vote of this step: `accel` (g) and its unit vector (`None`: rejected); `usable`
    /// is `false` when the sample is rejected or gated; `turn` is the step's turn when the
    /// gyro reading was valid; `rest` is `Rest(n−1)` (a filter that diverged restarts there).
    fn vote(
        &mut self,
        rest: [T; 3],
        accel: [T; 3],
        unit: Option<[T; 3]>,
        usable: bool,
        turn: Option<&Turn<T>>,
        k: &StepCoefs<T>,
    ) -> Option<[T; 3]>;
}

impl<T: Scalar> GyroStage<T> for () {
    #[inline(always)]
    fn retime(&mut self, _: &StepCoefs<T>) {}
    #[inline(always)]
    fn correct(&mut self, gyro: [T; 3], _: Option<T>, _: &StepCoefs<T>) -> [T; 3] {
        gyro
    }
    fn bias(&self) -> [T; 3] {
        [T::ZERO; 3]
    }
    fn set_bias(&mut self, _: [T; 3]) {}
    fn reset(&mut self) {}
}

impl<T: Scalar> Integration<T> for () {
    #[inline(always)]
    fn rates(&mut self, gyro: [T; 3]) -> [T; 3] {
        gyro
    }
    #[inline(always)]
    fn reset(&mut self, _: [T; 3]) {}
}

impl<T: Scalar> Gate<T> for () {
    #[inline(always)]
    fn rejects(&self, _: T) -> bool {
        false
    }
}

impl<T: Scalar> AccelFilter<T> for () {
    #[inline(always)]
    fn turns(&self) -> bool {
        false
    }
    #[inline(always)]
    fn retime(&mut self, _: &StepCoefs<T>) {}
    #[inline(always)]
    fn reset(&mut self, _: [T; 3]) {}
    #[inline(always)]
    fn vote(
        &mut self,
        _: [T; 3],
        _: [T; 3],
        unit: Option<[T; 3]>,
        usable: bool,
        _: Option<&Turn<T>>,
        _: &StepCoefs<T>,
    ) -> Option<[T; 3]> {
        unit.filter(|_| usable)
    }
}

impl<T: Scalar, S: GyroStage<T>> GyroStage<T> for Option<S> {
    fn retime(&mut self, k: &StepCoefs<T>) {
        if let Some(s) = self {
            s.retime(k);
        }
    }
    fn correct(&mut self, gyro: [T; 3], accel_norm: Option<T>, k: &StepCoefs<T>) -> [T; 3] {
        match self {
            Some(s) => s.correct(gyro, accel_norm, k),
            None => gyro,
        }
    }
    fn bias(&self) -> [T; 3] {
        match self {
            Some(s) => s.bias(),
            None => [T::ZERO; 3],
        }
    }
    fn set_bias(&mut self, bias: [T; 3]) {
        if let Some(s) = self {
            s.set_bias(bias);
        }
    }
    fn reset(&mut self) {
        if let Some(s) = self {
            s.reset();
        }
    }
}

impl<T: Scalar, S: Integration<T>> Integration<T> for Option<S> {
    fn rates(&mut self, gyro: [T; 3]) -> [T; 3] {
        match self {
            Some(s) => s.rates(gyro),
            None => gyro,
        }
    }
    fn reset(&mut self, gyro: [T; 3]) {
        if let Some(s) = self {
            s.reset(gyro);
        }
    }
}

impl<T: Scalar, S: Gate<T>> Gate<T> for Option<S> {
    fn rejects(&self, accel_norm: T) -> bool {
        match self {
            Some(s) => s.rejects(accel_norm),
            None => false,
        }
    }
}

impl<T: Scalar, S: AccelFilter<T>> AccelFilter<T> for Option<S> {
    fn turns(&self) -> bool {
        match self {
            Some(s) => s.turns(),
            None => false,
        }
    }
    fn retime(&mut self, k: &StepCoefs<T>) {
        if let Some(s) = self {
            s.retime(k);
        }
    }
    fn reset(&mut self, accel: [T; 3]) {
        if let Some(s) = self {
            s.reset(accel);
        }
    }
    fn vote(
        &mut self,
        rest: [T; 3],
        accel: [T; 3],
        unit: Option<[T; 3]>,
        usable: bool,
        turn: Option<&Turn<T>>,
        k: &StepCoefs<T>,
    ) -> Option<[T; 3]> {
        match self {
            Some(s) => s.vote(rest, accel, unit, usable, turn, k),
            None => unit.filter(|_| usable),
        }
    }
}
