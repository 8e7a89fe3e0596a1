//! Optional stages of the estimator, each a type parameter of
//! [`Estimator`](crate::Estimator): `()` when off (zero-sized, nothing linked),
//! the stage's type when on, `Option<Stage>` when host code chooses at run time.
//!
//! * [`GyroStage`]: the gyro bias ([`BiasEstimator`]);
//! * [`Integration`]: the integration rule ([`Trapezoid`]);
//! * [`Gate`]: acceleration gating ([`AccelGate`]);
//! * [`AccelFilter`]: the accelerometer low-pass in the gyro-turned frame ([`AccelLowPass`],
//!   and [`AccelLowPass2`], which with the estimator's weight makes one second-order
//!   low-pass).
//!
//! Beyond those, for the field: [`BiasTracker`] (a [`GyroStage`]: the bias from a rest
//! detector on the gyro alone and, in motion, from the accelerometer's disagreement),
//! [`AccelRejection`] (a [`Gate`]: the accelerometer against the gyro-predicted gravity, with
//! recovery) and [`RangeCheck`] (a [`Gate`]: the sensors' full scales, for the over-range
//! flags). Two gates combine as a pair `(G1, G2)`.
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
//! assert!(out.accel_gated());
//! # Ok::<(), inclino::ConfigError>(())
//! ```

mod bias;
mod gate;
mod lowpass;
mod lowpass2;
mod range;
mod rejection;
mod tracking;
mod trapezoid;

pub use bias::{BiasEstimator, GyroBias};
pub use gate::AccelGate;
pub use lowpass::AccelLowPass;
pub use lowpass2::AccelLowPass2;
pub use range::{RangeCheck, SensorRange};
pub use rejection::{AccelRejection, Rejection};
pub use tracking::{BiasTracker, BiasTracking};
pub use trapezoid::Trapezoid;

use crate::estimator::{AccWeight, StepCoefs, Turn};
use crate::scalar::Scalar;

/// A stage on the gyro reading before it is integrated: the bias estimate.
pub trait GyroStage<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// Follows a new time step.
    fn retime(&mut self, k: &StepCoefs<T>);
    /// Tracks the bias on a finite reading `gyro` (rad/s) and returns it corrected;
    /// `accel` is `(Racc, |Racc|)`, g, when the accelerometer sample was valid.
    fn correct(&mut self, gyro: [T; 3], accel: Option<([T; 3], T)>, k: &StepCoefs<T>) -> [T; 3];
    /// The bias estimate, rad/s.
    fn bias(&self) -> [T; 3];
    /// Sets the bias estimate, rad/s.
    fn set_bias(&mut self, bias: [T; 3]);
    /// Forgets the estimate and restarts the start-up calibration.
    fn reset(&mut self);
    /// After the step: `rest` is `Rest(n)` and `vote` the accelerometer's vote of the step
    /// (unit vectors, sensor frame), for a stage that corrects the bias in motion.
    #[inline(always)]
    fn feedback(&mut self, rest: [T; 3], vote: [T; 3], k: &StepCoefs<T>) {
        let _ = (rest, vote, k);
    }
    /// Whether the bias estimate is calibrated (see each stage; `false` without a stage).
    #[inline(always)]
    fn calibrated(&self) -> bool {
        false
    }
    /// After [`GyroStage::correct`]: when the stage's rest detector holds and it has a tilt
    /// time constant at rest, the accelerometer weight of this step (`T/τ_rest`, or the
    /// estimator's own when larger); `None` otherwise, and always without a stage. At rest
    /// the accelerometer measures gravity alone, so the estimator then trusts it more,
    /// bypasses the accelerometer low-pass and lets the gates pass the sample.
    #[inline(always)]
    fn rest_weight(&self) -> Option<AccWeight<T>> {
        None
    }
    /// After [`GyroStage::correct`], when not at rest: during the stage's start-up phase the
    /// accelerometer weight of this step (the mean of the samples since the start, or the
    /// estimator's own weight `k.w_acc` when larger); `None` after it, and always without a
    /// stage. The estimator then bypasses the accelerometer low-pass, which restarts from
    /// the estimate when the phase ends, and the gates still screen the sample.
    #[inline(always)]
    fn start_up_weight(&self, k: &StepCoefs<T>) -> Option<AccWeight<T>> {
        let _ = k;
        None
    }
    /// Whether the stage may have a start-up phase ([`GyroStage::start_up_weight`]): a
    /// compile-time switch, so that an estimator without one links none of its code.
    const STARTS_UP: bool = false;
}

/// How the rates of a step are formed from the readings.
pub trait Integration<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// The rates to integrate over this step from the (finite, corrected) reading, rad/s.
    fn rates(&mut self, gyro: [T; 3]) -> [T; 3];
    /// Sets the previous reading, rad/s.
    fn reset(&mut self, gyro: [T; 3]);
}

/// What a gate sees of one step (after initialization, for a valid accelerometer sample).
#[derive(Clone, Copy, Debug)]
pub struct Screen<'a, T: Scalar> {
    /// `Racc(n)`, g.
    pub accel: [T; 3],
    /// `Racc(n)/|Racc(n)|`.
    pub unit: [T; 3],
    /// `|Racc(n)|`, g.
    pub accel_norm: T,
    /// `Rest(n−1)`, a unit vector.
    pub rest: [T; 3],
    /// The rates integrated over this step, rad/s (`None`: the gyro reading was rejected).
    pub rates: Option<[T; 3]>,
    /// The coefficients of the step.
    pub k: &'a StepCoefs<T>,
    /// The bias stage's rest detector holds ([`GyroStage::rest_weight`]): a gate that tests
    /// for linear acceleration lets the sample in (a range check still rejects a clipped
    /// one).
    pub at_rest: bool,
}

/// A gate's decision for one step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Verdict {
    /// Leave the accelerometer sample out of this step.
    pub rejected: bool,
    /// The gate is in recovery: it lets the accelerometer in although it disagrees.
    pub recovering: bool,
}

/// Whether a valid accelerometer sample is used in this step.
pub trait Gate<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// `true` to leave out a sample of magnitude `accel_norm`, g.
    fn rejects(&self, accel_norm: T) -> bool;
    /// The decision of one step (the default: [`Gate::rejects`] on `|Racc|`, except at
    /// rest).
    #[inline(always)]
    fn screen(&mut self, s: &Screen<'_, T>) -> Verdict {
        Verdict {
            rejected: !s.at_rest && self.rejects(s.accel_norm),
            recovering: false,
        }
    }
    /// `[accelerometer, gyro]` over range: the raw readings `accel` (g) and `gyro` (rad/s)
    /// reach a full scale (the default: never).
    #[inline(always)]
    fn over_range(&self, accel: [T; 3], gyro: [T; 3]) -> [bool; 2] {
        let _ = (accel, gyro);
        [false, false]
    }
    /// Forgets the gate's state (recovery clocks).
    #[inline(always)]
    fn reset(&mut self) {}
}

/// Two gates: a sample is rejected when either rejects it; the flags of both are reported.
impl<T: Scalar, A: Gate<T>, B: Gate<T>> Gate<T> for (A, B) {
    fn rejects(&self, accel_norm: T) -> bool {
        self.0.rejects(accel_norm) || self.1.rejects(accel_norm)
    }
    fn screen(&mut self, s: &Screen<'_, T>) -> Verdict {
        let (a, b) = (self.0.screen(s), self.1.screen(s));
        Verdict {
            rejected: a.rejected || b.rejected,
            recovering: a.recovering || b.recovering,
        }
    }
    fn over_range(&self, accel: [T; 3], gyro: [T; 3]) -> [bool; 2] {
        let ([a0, a1], [b0, b1]) = (
            self.0.over_range(accel, gyro),
            self.1.over_range(accel, gyro),
        );
        [a0 || b0, a1 || b1]
    }
    fn reset(&mut self) {
        self.0.reset();
        self.1.reset();
    }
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
    fn correct(&mut self, gyro: [T; 3], _: Option<([T; 3], T)>, _: &StepCoefs<T>) -> [T; 3] {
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
    fn correct(&mut self, gyro: [T; 3], accel: Option<([T; 3], T)>, k: &StepCoefs<T>) -> [T; 3] {
        match self {
            Some(s) => s.correct(gyro, accel, k),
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
    fn feedback(&mut self, rest: [T; 3], vote: [T; 3], k: &StepCoefs<T>) {
        if let Some(s) = self {
            s.feedback(rest, vote, k);
        }
    }
    fn calibrated(&self) -> bool {
        match self {
            Some(s) => s.calibrated(),
            None => false,
        }
    }
    fn rest_weight(&self) -> Option<AccWeight<T>> {
        match self {
            Some(s) => s.rest_weight(),
            None => None,
        }
    }
    fn start_up_weight(&self, k: &StepCoefs<T>) -> Option<AccWeight<T>> {
        match self {
            Some(s) => s.start_up_weight(k),
            None => None,
        }
    }
    const STARTS_UP: bool = S::STARTS_UP;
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
    fn screen(&mut self, s: &Screen<'_, T>) -> Verdict {
        match self {
            Some(g) => g.screen(s),
            None => Verdict::default(),
        }
    }
    fn over_range(&self, accel: [T; 3], gyro: [T; 3]) -> [bool; 2] {
        match self {
            Some(g) => g.over_range(accel, gyro),
            None => [false, false],
        }
    }
    fn reset(&mut self) {
        if let Some(g) = self {
            g.reset();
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
