//! The shared kernel of every mode: the estimator type, its weight, its per-step
//! coefficients, the update driver and its output.
//!
//! An [`Estimator`] is a mode ([`Article`](crate::Article) or
//! [`Rotation`](crate::Rotation)) plus optional stages, each a type parameter: a gyro-bias
//! stage, the integration rule, an acceleration gate and an accelerometer low-pass. A stage
//! that is off is `()`: zero-sized, and none of its code is linked. Host code that chooses
//! stages at run time uses `Option<Stage>` in the same place ([`crate::Config`] builds
//! such a [`DynEstimator`](crate::DynEstimator)). Every constructor is a `const fn`, so a
//! firmware builds its estimator at compile time:
//!
//! ```
//! use inclino::fixed::types::I6F10;
//! use inclino::{Estimator, Rotation, TimeStep, Weight};
//!
//! const EST: Estimator<I6F10, Rotation<I6F10>> =
//!     match Estimator::new(Rotation::new(), Weight::TimeConstant(1.0)) {
//!         Ok(e) => e,
//!         Err(e) => panic!("{}", e.message()), // a compile error, never a run-time panic
//!     };
//! const DT: TimeStep<I6F10> = match TimeStep::from_hz(100) { Ok(t) => t, Err(_) => panic!() };
//!
//! let mut est = EST;
//! let q = I6F10::from_num;
//! let out = est.update([q(0.0), q(0.0), q(1.0)], [q(0.0); 3], DT);
//! assert!(out.initialized());
//! ```
//!
//! Symbols follow the article (`Rest`, `Racc`, `Rgyro`, `wGyro`), see `docs/ALGORITHM.md`.

use crate::error::ConfigError;
use crate::qmath::{copy3, copy3_avr};
use crate::scalar::{map3, AccCoef, AccForm, Coef, Format, Scalar, Value};
use crate::stages::{AccelFilter, Gate, GyroStage, Integration, Screen};
use crate::time::TimeStep;

/// How much the gyro is trusted over the accelerometer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Weight {
    /// The article's `wGyro ≥ 0` (dimensionless; it suggests 5..20 at low sample rates):
    /// `Rest = (Racc + Rgyro·wGyro) / (1 + wGyro)` whatever the time step.
    WGyro(f64),
    /// A time constant `τ > 0`, s: `1/(1 + wGyro) = T/τ` follows the time step, so one
    /// setting works at any sample rate.
    TimeConstant(f64),
}

/// The weight as coefficients: constant, or per second (times the step).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum WeightCoef<T: Scalar> {
    /// `1/(1 + wGyro)`.
    Constant(Coef<T>),
    /// `1/τ`, per second.
    PerSecond(Coef<T>),
}

impl Weight {
    const fn coef<T: Scalar>(self) -> Result<WeightCoef<T>, ConfigError> {
        match self {
            Weight::WGyro(w) => {
                if !(w.is_finite() && w >= 0.0) {
                    return Err(ConfigError::WGyro);
                }
                match Coef::from_f64(1.0 / (1.0 + w)) {
                    Some(w_acc) => Ok(WeightCoef::Constant(w_acc)),
                    None => Err(ConfigError::NotRepresentable),
                }
            }
            Weight::TimeConstant(tau) => {
                if !(tau.is_finite() && tau > 0.0) {
                    return Err(ConfigError::TimeConstant);
                }
                match Coef::from_f64(1.0 / tau) {
                    Some(c) => Ok(WeightCoef::PerSecond(c)),
                    None => Err(ConfigError::NotRepresentable),
                }
            }
        }
    }
}

/// The coefficients of the current time step, shared by the mode and the stages
/// (recomputed, in integer arithmetic for Q formats, only when the step changes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepCoefs<T: Scalar> {
    /// `T`, s.
    pub dt: Coef<T>,
    /// `2T`, s, as the accumulator multiply takes it (a turn's first-order term, of `ω/2`).
    pub two_dt: AccCoef<T>,
    /// `T` as unsigned Q16.16 seconds (time counters).
    pub dt_q16: u32,
    /// The accelerometer's weight `1/(1 + wGyro)` (or `T/τ`); the gyro's is one minus it,
    /// applied as `Rgyro + wa·(Racc − Rgyro)`.
    pub w_acc: Coef<T>,
    /// The weight in the accumulator multiply's form, where the format needs a second form
    /// ([`StepCoefs::acc_w`]).
    w_form: T::AccForm,
}

impl<T: Scalar> StepCoefs<T> {
    /// No step yet (`dt_q16` 0: the first step forms the coefficients).
    pub(crate) const ZERO: Self = StepCoefs {
        dt: Coef::ZERO,
        two_dt: AccCoef::ZERO,
        dt_q16: 0,
        w_acc: Coef::ZERO,
        w_form: <T::AccForm as AccForm<T>>::ZERO,
    };

    /// The coefficients of a step `dt` with the accelerometer weight `w_acc` (the unit
    /// tests').
    #[cfg(test)]
    pub(crate) fn new(dt: Coef<T>, w_acc: Coef<T>) -> Self {
        Self::after(&Self::ZERO, dt, w_acc)
    }

    /// The coefficients of a step `dt` with the accelerometer weight `w_acc`, reusing the
    /// weight's form from `prev` when the weight is the same (a constant weight).
    #[inline(always)]
    pub(crate) fn after(prev: &Self, dt: Coef<T>, w_acc: Coef<T>) -> Self {
        StepCoefs {
            dt,
            two_dt: dt.double_for_acc(),
            dt_q16: dt.to_q16().max(1),
            w_acc,
            w_form: if w_acc == prev.w_acc {
                prev.w_form
            } else {
                AccForm::of(w_acc)
            },
        }
    }

    /// The same step with the accelerometer weight `w` (formed when the step changed).
    #[inline]
    pub(crate) fn with_weight(&self, w: AccWeight<T>) -> Self {
        StepCoefs {
            w_acc: w.coef,
            w_form: w.form,
            ..*self
        }
    }

    /// `T`, s, as the accumulator multiply takes it (a turn's second-order term): half of
    /// [`StepCoefs::two_dt`]'s mantissa in the 32-bit formats (floored: at most one bit of
    /// its 24 or more), the step itself otherwise.
    #[inline(always)]
    pub fn acc_dt(&self) -> AccCoef<T> {
        match T::FORMAT {
            Format::Fixed { bits, .. } if bits > 16 => self.two_dt.halved_mantissa(),
            _ => AccCoef(self.dt),
        }
    }

    /// The accelerometer's weight as the accumulator multiply takes it.
    #[inline(always)]
    pub fn acc_w(&self) -> AccCoef<T> {
        self.w_form.get(self.w_acc)
    }

    /// The accelerometer's weight with its form.
    #[inline(always)]
    pub(crate) fn weight(&self) -> AccWeight<T> {
        AccWeight {
            coef: self.w_acc,
            form: self.w_form,
        }
    }
}

/// An accelerometer weight and its form for the accumulator multiply
/// ([`StepCoefs::acc_w`]): what a stage's tilt correction at rest forms when the step
/// changes ([`GyroStage::rest_weight`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccWeight<T: Scalar> {
    /// The weight.
    pub coef: Coef<T>,
    form: T::AccForm,
}

impl<T: Scalar> AccWeight<T> {
    /// Zero.
    pub(crate) const ZERO: Self = AccWeight {
        coef: Coef::ZERO,
        form: <T::AccForm as AccForm<T>>::ZERO,
    };

    /// One (a step that takes the sample).
    pub(crate) const ONE: Self = AccWeight {
        coef: Coef::ONE,
        form: <T::AccForm as AccForm<T>>::ONE,
    };

    /// The weight `c` with its form.
    #[inline]
    pub fn of(c: Coef<T>) -> Self {
        AccWeight {
            coef: c,
            form: AccForm::of(c),
        }
    }
}

/// The gyro rates of one step in the two forms a turn of a vector uses.
#[derive(Clone, Copy, Debug)]
pub struct Turn<T> {
    /// `ω/2`, rad/s.
    pub half: [T; 3],
    /// `d = ω·T`, rad.
    pub step: [T; 3],
}

impl<T: Scalar> Turn<T> {
    /// The turn of rates `w` (rad/s) over a step `dt`.
    #[inline]
    pub fn new(w: [T; 3], dt: Coef<T>) -> Self {
        // Written out, without closures (at opt-level "z" on AVR a closure stays a call).
        let [w0, w1, w2] = w;
        Turn {
            half: [w0.half(), w1.half(), w2.half()],
            step: [w0.mul_coef(dt), w1.mul_coef(dt), w2.mul_coef(dt)],
        }
    }
}

/// What a mode does with one step: `Rest(n)` from `Rest(n−1)`, the gyro rates and the
/// accelerometer's vote. Implemented by [`Article`](crate::Article),
/// [`Rotation`](crate::Rotation) and [`AnyMode`](crate::AnyMode).
pub trait Mode<T: Scalar>: Copy + core::fmt::Debug + Send + Sync {
    /// Whether the step uses the turn of the rates ([`Turn`]).
    fn turns(&self) -> bool;
    /// Sets the mode's own state from `Rest` (a unit vector).
    fn reset(&mut self, rest: [T; 3]);
    /// One step. `rates`: the integrated gyro rates `[ω_x, ω_y, ω_z]`, rad/s (`None`: the
    /// gyro reading was rejected); `turn`: their turn when [`Mode::turns`]; `vote`: the
    /// accelerometer's unit vector, if any. Returns whether the Rz ≈ 0 fallback was taken.
    fn step(
        &mut self,
        rest: &mut [T; 3],
        rates: Option<[T; 3]>,
        turn: Option<&Turn<T>>,
        vote: Option<[T; 3]>,
        k: &StepCoefs<T>,
    ) -> bool;
}

/// What one update produced: `Rest(n)`, `|Racc|` and the step's flags, read by the methods
/// below. The flags are the bits of one word: an update writes it once, where eleven
/// `bool` fields were eleven byte stores (on AVR the constant ones a `memset` call).
#[derive(Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Output<T> {
    /// `Rest(n)`: the estimated direction of "up" in the sensor frame, a unit
    /// vector (what a resting accelerometer reads, normalized). Equal to the
    /// direction cosines `(cosX, cosY, cosZ)`.
    pub rest: [T; 3],
    /// `|Racc|`, g (zero when the accelerometer sample was rejected).
    pub accel_norm: T,
    /// The flags, one bit each (the constants below).
    flags: u16,
}

/// [`Output::fallback`]'s bit.
const FALLBACK: u16 = 1 << 0;
/// [`Output::accel_rejected`]'s bit.
const ACCEL_REJECTED: u16 = 1 << 1;
/// [`Output::accel_gated`]'s bit.
const ACCEL_GATED: u16 = 1 << 2;
/// [`Output::gyro_rejected`]'s bit.
const GYRO_REJECTED: u16 = 1 << 3;
/// [`Output::initialized`]'s bit.
const INITIALIZED: u16 = 1 << 4;
/// [`Output::recovered`]'s bit.
const RECOVERED: u16 = 1 << 5;
/// [`Output::accel_over_range`]'s bit.
const ACCEL_OVER_RANGE: u16 = 1 << 6;
/// [`Output::gyro_over_range`]'s bit.
const GYRO_OVER_RANGE: u16 = 1 << 7;
/// [`Output::bias_calibrated`]'s bit.
const BIAS_CALIBRATED: u16 = 1 << 8;
/// [`Output::accel_recovering`]'s bit.
const ACCEL_RECOVERING: u16 = 1 << 9;
/// [`Output::at_rest`]'s bit.
const AT_REST: u16 = 1 << 10;

/// `bit` when `on`, else 0.
#[inline(always)]
const fn flag(on: bool, bit: u16) -> u16 {
    if on {
        bit
    } else {
        0
    }
}

impl<T> Output<T> {
    /// The Rz ≈ 0 fallback was taken: `Rgyro = Rest(n−1)`.
    #[inline]
    pub const fn fallback(&self) -> bool {
        self.flags & FALLBACK != 0
    }
    /// The accelerometer sample was zero, NaN or infinite and was not used
    /// (this step used the gyro alone; before initialization, nothing changed).
    #[inline]
    pub const fn accel_rejected(&self) -> bool {
        self.flags & ACCEL_REJECTED != 0
    }
    /// The accelerometer sample was valid but gated out by the gate stage (`||Racc| − 1|`
    /// above the gate, a disagreement with the gyro, or over range): this step used the
    /// gyro alone.
    #[inline]
    pub const fn accel_gated(&self) -> bool {
        self.flags & ACCEL_GATED != 0
    }
    /// A gyro rate was NaN or infinite; `Rgyro = Rest(n−1)` was used instead.
    #[inline]
    pub const fn gyro_rejected(&self) -> bool {
        self.flags & GYRO_REJECTED != 0
    }
    /// The state holds an estimate (a valid accelerometer sample has been seen).
    #[inline]
    pub const fn initialized(&self) -> bool {
        self.flags & INITIALIZED != 0
    }
    /// The accelerometer had disagreed with `Rest` by more than [`RECOVERY_ANGLE_DEG`]
    /// for [`RECOVERY_S`] of usable samples: `Rest` (and the low-pass) were set to the
    /// sample (a state the weighted average cannot leave, such as the antipode, cannot last).
    #[inline]
    pub const fn recovered(&self) -> bool {
        self.flags & RECOVERED != 0
    }
    /// An accelerometer component reached the full scale of a range stage
    /// ([`RangeCheck`](crate::stages::RangeCheck)): the reading is clipped, and the sample
    /// was not used. Always `false` without a range stage.
    #[inline]
    pub const fn accel_over_range(&self) -> bool {
        self.flags & ACCEL_OVER_RANGE != 0
    }
    /// A gyro component reached the full scale of a range stage (or the largest value the
    /// numeric type holds): the rate is clipped, and `Rest` turned by less than the sensor
    /// did. Always `false` without a range stage.
    #[inline]
    pub const fn gyro_over_range(&self) -> bool {
        self.flags & GYRO_OVER_RANGE != 0
    }
    /// The bias stage has calibrated the gyro bias (its own rule: see
    /// [`BiasEstimator`](crate::BiasEstimator), [`BiasTracker`](crate::stages::BiasTracker)).
    /// Always `false` without a bias stage: the rates are used as given.
    #[inline]
    pub const fn bias_calibrated(&self) -> bool {
        self.flags & BIAS_CALIBRATED != 0
    }
    /// The acceleration gate is in recovery ([`AccelRejection`](crate::stages::AccelRejection)):
    /// it had rejected the accelerometer for its recovery period, and now lets every sample in
    /// until they agree with the gyro again.
    #[inline]
    pub const fn accel_recovering(&self) -> bool {
        self.flags & ACCEL_RECOVERING != 0
    }
    /// The bias stage's rest detector held and its tilt time constant at rest applied
    /// ([`GyroBias::tilt_tau_at_rest_s`](crate::GyroBias::tilt_tau_at_rest_s),
    /// [`BiasTracking::tilt_tau_at_rest_s`](crate::stages::BiasTracking::tilt_tau_at_rest_s)):
    /// the estimate was not turned by the gyro (`Rgyro = Rest(n−1)`), the accelerometer's
    /// weight was raised, its low-pass bypassed and the gates let the sample in. Always
    /// `false` without a bias stage.
    #[inline]
    pub const fn at_rest(&self) -> bool {
        self.flags & AT_REST != 0
    }
}

impl<T: core::fmt::Debug> core::fmt::Debug for Output<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Output")
            .field("rest", &self.rest)
            .field("accel_norm", &self.accel_norm)
            .field("fallback", &self.fallback())
            .field("accel_rejected", &self.accel_rejected())
            .field("accel_gated", &self.accel_gated())
            .field("gyro_rejected", &self.gyro_rejected())
            .field("initialized", &self.initialized())
            .field("recovered", &self.recovered())
            .field("accel_over_range", &self.accel_over_range())
            .field("gyro_over_range", &self.gyro_over_range())
            .field("bias_calibrated", &self.bias_calibrated())
            .field("accel_recovering", &self.accel_recovering())
            .field("at_rest", &self.at_rest())
            .finish()
    }
}

/// The disagreement between the accelerometer's vote and `Rest` beyond which the recovery
/// clock runs, degrees (a sustained horizontal acceleration of `tan 60° ≈ 1.7 g`).
pub const RECOVERY_ANGLE_DEG: u32 = 60;
/// How long the vote must disagree before `Rest` is set to it, s.
pub const RECOVERY_S: u32 = 1;

/// The estimator: a mode `M` and its stages (`B` gyro bias, `I` integration rule, `G`
/// acceleration gate, `L` accelerometer low-pass; `()` for a stage that is off), the weight,
/// the coefficients of the current time step and `Rest`.
#[derive(Clone, Copy, Debug)]
pub struct Estimator<T: Scalar, M, B = (), I = (), G = (), L = ()> {
    mode: M,
    bias: B,
    integration: I,
    gate: G,
    lowpass: L,
    weight: WeightCoef<T>,
    k: StepCoefs<T>,
    rest: [T; 3],
    initialized: bool,
    /// How long the vote has disagreed with `Rest`, Q16.16 s.
    disagree_q16: u32,
}

impl<T: Scalar, M: Mode<T>> Estimator<T, M> {
    /// An uninitialized estimator of mode `mode` with weight `weight`, no stage on (the
    /// first valid accelerometer sample initializes it: `Rest(0) = Racc(0)/|Racc(0)|`).
    pub const fn new(mode: M, weight: Weight) -> Result<Self, ConfigError> {
        let weight = match weight.coef::<T>() {
            Ok(w) => w,
            Err(e) => return Err(e),
        };
        Ok(Estimator {
            mode,
            bias: (),
            integration: (),
            gate: (),
            lowpass: (),
            weight,
            k: StepCoefs::ZERO,
            rest: [T::ZERO, T::ZERO, T::ONE],
            initialized: false,
            disagree_q16: 0,
        })
    }
}

impl<T: Scalar, M: Copy, B: Copy, I: Copy, G: Copy, L: Copy> Estimator<T, M, B, I, G, L> {
    /// The same estimator with the gyro-bias stage `bias`
    /// ([`BiasEstimator`](crate::BiasEstimator)).
    pub const fn with_bias<B2: Copy>(self, bias: B2) -> Estimator<T, M, B2, I, G, L> {
        Estimator {
            mode: self.mode,
            bias,
            integration: self.integration,
            gate: self.gate,
            lowpass: self.lowpass,
            weight: self.weight,
            k: self.k,
            rest: self.rest,
            initialized: self.initialized,
            disagree_q16: self.disagree_q16,
        }
    }
    /// The same estimator with the integration rule `rule` ([`Trapezoid`](crate::Trapezoid)).
    pub const fn with_integration<I2: Copy>(self, rule: I2) -> Estimator<T, M, B, I2, G, L> {
        Estimator {
            mode: self.mode,
            bias: self.bias,
            integration: rule,
            gate: self.gate,
            lowpass: self.lowpass,
            weight: self.weight,
            k: self.k,
            rest: self.rest,
            initialized: self.initialized,
            disagree_q16: self.disagree_q16,
        }
    }
    /// The same estimator with the acceleration gate `gate` ([`AccelGate`](crate::AccelGate)).
    pub const fn with_gate<G2: Copy>(self, gate: G2) -> Estimator<T, M, B, I, G2, L> {
        Estimator {
            mode: self.mode,
            bias: self.bias,
            integration: self.integration,
            gate,
            lowpass: self.lowpass,
            weight: self.weight,
            k: self.k,
            rest: self.rest,
            initialized: self.initialized,
            disagree_q16: self.disagree_q16,
        }
    }
    /// The same estimator with the accelerometer low-pass `lowpass`
    /// ([`AccelLowPass`](crate::AccelLowPass)).
    pub const fn with_lowpass<L2: Copy>(self, lowpass: L2) -> Estimator<T, M, B, I, G, L2> {
        Estimator {
            mode: self.mode,
            bias: self.bias,
            integration: self.integration,
            gate: self.gate,
            lowpass,
            weight: self.weight,
            k: self.k,
            rest: self.rest,
            initialized: self.initialized,
            disagree_q16: self.disagree_q16,
        }
    }
}

impl<T, M, B, I, G, L> Estimator<T, M, B, I, G, L>
where
    T: Scalar,
    M: Mode<T>,
    B: GyroStage<T>,
    I: Integration<T>,
    G: Gate<T>,
    L: AccelFilter<T>,
{
    /// Makes the coefficients follow the time step: integer multiplies for Q formats, and
    /// only when the step differs from the last one.
    #[inline]
    fn retime(&mut self, dt: TimeStep<T>) {
        if self.k.dt == dt.coef && self.k.dt_q16 != 0 {
            return;
        }
        self.recompute(dt);
    }

    /// The coefficients of a new time step: a function of its own, so that the step's code
    /// keeps its registers when the step does not change.
    #[inline(never)]
    fn recompute(&mut self, dt: TimeStep<T>) {
        let d = dt.coef;
        let w_acc = match self.weight {
            WeightCoef::Constant(w_acc) => w_acc,
            WeightCoef::PerSecond(rate) => rate.step_fraction(d),
        };
        self.k = StepCoefs::after(&self.k, d, w_acc);
        self.bias.retime(&self.k);
        self.lowpass.retime(&self.k);
    }

    /// One step of the filter.
    ///
    /// * `accel`: `Racc(n)`, the accelerometer reading, g, sensor frame.
    /// * `gyro`: the gyro reading `[ω_x, ω_y, ω_z]`, rad/s, sensor frame.
    /// * `dt`: `T`, the time since the previous sample.
    ///
    /// Never panics. Bad samples have a defined outcome, flagged in the output,
    /// and `Rest` stays a unit vector:
    /// * accelerometer zero (free fall), NaN or infinite: the gyro step still
    ///   happens and `Rest(n) = Rgyro` (before initialization: nothing changes);
    /// * a gyro rate NaN or infinite: `Rgyro = Rest(n−1)`, and the previous
    ///   rates and the bias are kept;
    /// * the first valid accelerometer sample sets `Rest = Racc / |Racc|`.
    #[cfg_attr(target_arch = "avr", optimize(speed))] // see the crate root
    pub fn update(&mut self, accel: [T; 3], gyro: [T; 3], dt: TimeStep<T>) -> Output<T> {
        let acc = T::normalize3(accel);
        let [gx, gy, gz] = gyro;
        let gyro_ok = gx.is_finite() && gy.is_finite() && gz.is_finite();
        let [accel_over, gyro_over] = self.gate.over_range(accel, gyro);
        // Built here and completed as the step goes (the flags word in memory, not held in
        // registers through the step).
        let mut out = Output {
            rest: copy3(&self.rest),
            accel_norm: match acc {
                Some((_, n)) => n,
                None => T::ZERO,
            },
            flags: flag(acc.is_none(), ACCEL_REJECTED)
                | flag(!gyro_ok, GYRO_REJECTED)
                | flag(accel_over, ACCEL_OVER_RANGE)
                | flag(gyro_over, GYRO_OVER_RANGE)
                | flag(self.initialized, INITIALIZED),
        };
        self.retime(dt);
        let gyro = if gyro_ok {
            self.bias
                .correct(gyro, acc.map(|(_, n)| (accel, n)), &self.k)
        } else {
            gyro
        };
        out.flags |= flag(self.bias.calibrated(), BIAS_CALIBRATED);
        // At rest (the bias stage's detector), the step's accelerometer weight.
        let rest_w = if gyro_ok {
            self.bias.rest_weight()
        } else {
            None
        };
        out.flags |= flag(rest_w.is_some(), AT_REST);

        if !self.initialized {
            if let Some((unit, _)) = acc {
                self.set_rest(unit, accel);
                if gyro_ok {
                    self.integration.reset(gyro);
                }
                out.rest = unit;
                out.flags |= INITIALIZED;
            }
            return out;
        }

        // The rates of this step (e.g. trapezoid: the mean of this and the previous).
        let rates = if gyro_ok {
            Some(self.integration.rates(gyro))
        } else {
            None
        };
        let gated = match acc {
            Some((unit, n)) => {
                let v = self.gate.screen(&Screen {
                    accel: copy3(&accel),
                    unit: copy3(&unit),
                    accel_norm: n,
                    rest: copy3(&self.rest),
                    rates,
                    k: &self.k,
                    at_rest: rest_w.is_some(),
                });
                out.flags |= flag(v.recovering, ACCEL_RECOVERING);
                v.rejected
            }
            None => false,
        };
        out.flags |= flag(gated, ACCEL_GATED);
        let usable = acc.is_some() && !gated;
        // At rest the gyro reads its bias error and noise: the estimate is not turned
        // (`Rgyro = Rest(n−1)`, with its guard bits).
        let rates = if rest_w.is_some() { None } else { rates };
        let turn = match rates {
            Some(w) if self.mode.turns() || self.lowpass.turns() => Some(Turn::new(w, self.k.dt)),
            _ => None,
        };
        // In the bias stage's start-up phase (not at rest), the mean of the samples since
        // the start: the low-pass, whose state would start from the first sample, is
        // bypassed as at rest.
        let start_w = match rest_w {
            None if gyro_ok => self.bias.start_up_weight(&self.k),
            _ => None,
        };
        // `B::STARTS_UP` is a constant, and `start_w` is `None` without a start-up phase: the
        // test only spells that out for the compiler. Without it the AVR build keeps this
        // `or` in an estimator without the phase (466 B of flash and 111 cycles per step in
        // the I16F16 tuned image, measured).
        let sample_w = if B::STARTS_UP {
            rest_w.or(start_w)
        } else {
            rest_w
        };
        let vote = match (sample_w, acc) {
            // At rest the sample is gravity: the low-pass restarts from it (the weighted
            // average at the rest weight still averages the noise).
            (Some(_), Some((unit, _))) if usable => {
                self.lowpass.reset(accel);
                Some(unit)
            }
            _ => self.lowpass.vote(
                copy3_avr(&self.rest),
                accel,
                acc.map(|(u, _)| u),
                usable,
                turn.as_ref(),
                &self.k,
            ),
        };
        // The recovery clock runs while the accelerometer sample itself (not the filtered
        // vote, which may be stale) disagrees with Rest by more than 60° (cos 60° = 1/2).
        if let (Some((unit, _)), true) = (acc, usable) {
            if dot(unit, self.rest) < T::ONE.half() {
                self.disagree_q16 = self.disagree_q16.saturating_add(self.k.dt_q16);
                if self.disagree_q16 >= RECOVERY_S << 16 {
                    self.disagree_q16 = 0;
                    self.set_rest(unit, accel);
                    out.rest = unit;
                    out.flags |= RECOVERED;
                    return out;
                }
            } else {
                self.disagree_q16 = 0;
            }
        }
        let sample_k;
        let k = match sample_w {
            Some(w) => {
                sample_k = self.k.with_weight(w);
                &sample_k
            }
            None => &self.k,
        };
        out.flags |= flag(
            self.mode
                .step(&mut self.rest, rates, turn.as_ref(), vote, k),
            FALLBACK,
        );
        if start_w.is_some() {
            // The low-pass goes on from the estimate, not from the last sample.
            self.lowpass.reset(self.rest);
        }
        if let Some(v) = vote {
            self.bias.feedback(self.rest, v, &self.k);
        }
        out.rest = copy3(&self.rest);
        out
    }

    fn set_rest(&mut self, unit: [T; 3], accel: [T; 3]) {
        self.rest = unit;
        self.mode.reset(unit);
        self.lowpass.reset(accel);
        self.initialized = true;
    }

    /// `Rest`: the current unit "up" vector in the sensor frame (`[0, 0, 1]`
    /// before initialization).
    pub fn rest(&self) -> [T; 3] {
        self.rest
    }

    /// Whether a valid accelerometer sample has initialized the state.
    pub fn is_initialized(&self) -> bool {
        self.initialized
    }

    /// Forgets the estimate (and the stages' state, the gyro bias included): the next valid
    /// accelerometer sample initializes it again. The settings are kept.
    pub fn reset(&mut self) {
        self.rest = [T::ZERO, T::ZERO, T::ONE];
        self.initialized = false;
        self.disagree_q16 = 0;
        self.mode.reset(self.rest);
        self.bias.reset();
        self.gate.reset();
        self.integration.reset([T::ZERO; 3]);
        self.lowpass.reset(self.rest);
    }

    /// The current gyro bias estimate, rad/s (zero without a bias stage).
    pub fn gyro_bias(&self) -> [T; 3] {
        self.bias.bias()
    }

    /// Sets the gyro bias estimate, rad/s (no effect without a bias stage).
    pub fn set_gyro_bias(&mut self, bias: [T; 3]) {
        self.bias.set_bias(bias);
    }

    /// Sets `Rest` to `v / |v|` and marks the state initialized; the previous
    /// gyro reading (trapezoid rule) is set to `prev_gyro` (`[ω_x, ω_y, ω_z]`,
    /// rad/s, bias already removed). Returns `false`, changing nothing, when `v`
    /// is zero or not finite or `prev_gyro` is not finite.
    pub fn set_state(&mut self, v: [T; 3], prev_gyro: [T; 3]) -> bool {
        let [px, py, pz] = prev_gyro;
        match T::normalize3(v) {
            Some((unit, _)) if px.is_finite() && py.is_finite() && pz.is_finite() => {
                self.set_rest(unit, unit);
                self.integration.reset(prev_gyro);
                true
            }
            _ => false,
        }
    }

    /// The inclination of `Rest` to each axis, `[Axr, Ayr, Azr]` in radians
    /// (`acos` of the direction cosines).
    pub fn inclination(&self) -> [T; 3] {
        map3(self.rest, acos)
    }

    /// The projection angles `[Axz, Ayz]` of `Rest`, radians:
    /// `atan2(RxEst, RzEst)` and `atan2(RyEst, RzEst)`.
    pub fn projection_angles(&self) -> [T; 2] {
        let [x, y, z] = self.rest;
        [T::atan2(x, z), T::atan2(y, z)]
    }

    /// The mode, with its settings.
    pub fn mode(&self) -> &M {
        &self.mode
    }

    /// The coefficients of the last time step (zero before the first update).
    pub fn step_coefs(&self) -> &StepCoefs<T> {
        &self.k
    }
}

/// Any estimator, whatever its mode and stages: what generic host code (the study, the
/// benches, the cost harness) drives.
pub trait TiltFilter<T: Scalar> {
    /// One step: see [`Estimator::update`].
    fn update(&mut self, accel: [T; 3], gyro: [T; 3], dt: TimeStep<T>) -> Output<T>;
    /// `Rest`, the current unit "up" vector in the sensor frame.
    fn rest(&self) -> [T; 3];
}

impl<T, M, B, I, G, L> TiltFilter<T> for Estimator<T, M, B, I, G, L>
where
    T: Scalar,
    M: Mode<T>,
    B: GyroStage<T>,
    I: Integration<T>,
    G: Gate<T>,
    L: AccelFilter<T>,
{
    #[inline]
    fn update(&mut self, accel: [T; 3], gyro: [T; 3], dt: TimeStep<T>) -> Output<T> {
        Estimator::update(self, accel, gyro, dt)
    }
    fn rest(&self) -> [T; 3] {
        self.rest
    }
}

/// `Rest` held with guard bits (the accumulator), and brought back to unit length after
/// each correction: shared by the modes, so that a correction smaller than an LSB still
/// moves the estimate (no dead band at rest in fixed point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct UnitAcc<T: Scalar> {
    /// `Rest` with guard bits; `Rest` is this rounded.
    pub(crate) acc: [T::Acc; 3],
    /// `| |R|² − 1 |` below which one Newton step leaves the length within an LSB
    /// (`2^-(F/2 + 1)`, fixed point only; floats always normalize exactly).
    newton_limit: Option<Value<T>>,
}

/// Newton steps before the last one in one update: from `| |R|² − 1 | ≤ 1/2` four bring
/// the error below `2^−21`, within the limit of every format (each step takes an error `e`
/// to about `−3e²/4`: 1/2, 0.19, 0.026, 5·10⁻⁴, 2·10⁻⁷).
const MAX_EXTRA_NEWTON_STEPS: u32 = 4;

impl<T: Scalar> UnitAcc<T> {
    pub(crate) const fn new() -> Self {
        let newton_limit = match T::FORMAT {
            Format::Fixed { frac, .. } => {
                Value::from_f64(crate::scalar::pow2(-((frac / 2 + 1) as i32)))
            }
            Format::F32 | Format::F64 => None,
        };
        UnitAcc {
            acc: [T::ACC_ZERO, T::ACC_ZERO, T::ACC_ONE],
            newton_limit,
        }
    }

    /// Sets the accumulator to a unit vector.
    #[inline]
    pub(crate) fn set(&mut self, unit: [T; 3]) {
        self.acc = map3(unit, T::to_acc);
    }

    /// `acc + w·(a − r)` per component, in the accumulator's precision.
    #[inline]
    #[cfg_attr(target_arch = "avr", optimize(speed))]
    pub(crate) fn correct(acc: [T::Acc; 3], a: [T; 3], r: [T; 3], w: AccCoef<T>) -> [T::Acc; 3] {
        let ([a0, a1, a2], [r0, r1, r2], [c0, c1, c2]) = (a, r, acc);
        [
            T::acc_mul_coef(c0, a0.sub_s(r0), w),
            T::acc_mul_coef(c1, a1.sub_s(r1), w),
            T::acc_mul_coef(c2, a2.sub_s(r2), w),
        ]
    }

    /// Takes `acc` as the new accumulator and brings it back to unit length: Newton steps
    /// on the accumulator, `R ← R − R·(|R|² − 1)/2` (the `(3 − |R|²)/2` form: each takes a
    /// length error `e` to about `−3e²/4`, and the guard bits are kept) while
    /// `| |R|² − 1 | ≤ 1/2`; one step when the error is already below the limit (the usual
    /// case: a step's turn and correction move the length by far less), more before it
    /// otherwise. Beyond 1/2 (a huge turn), and always for floats, an exact normalization.
    /// Returns `Rest`, unchanged from `prev` when `acc` is zero or not finite.
    #[inline]
    #[cfg_attr(target_arch = "avr", optimize(speed))]
    pub(crate) fn settle(&mut self, mut acc: [T::Acc; 3], prev: [T; 3]) -> [T; 3] {
        let mut now = map3(acc, T::from_acc);
        // Components within ±1.22 keep the exact length error inside the accumulator.
        if let Some(limit) = self
            .newton_limit
            .filter(|_| within(now, const { newton_range::<T>() }))
        {
            // The length error and the step are formed in the accumulator's precision:
            // rounded to the format, their quantization would push the vector sideways by
            // more than a small correction moves it, and hold it in a dead band.
            let mut e = T::len_err(now);
            let half = T::ONE.half();
            if e <= T::to_acc(half) && e >= T::to_acc(half.neg_s()) {
                // Steps until the error is within the limit (at most four from 1/2), then
                // the one that brings it below an LSB.
                let (hi, lo) = (T::to_acc(limit.get()), T::to_acc(limit.get().neg_s()));
                let mut extra = 0;
                loop {
                    let last = (e <= hi && e >= lo) || extra >= MAX_EXTRA_NEWTON_STEPS;
                    let [c0, c1, c2] = acc;
                    let [n0, n1, n2] = now;
                    acc = [
                        T::newton(c0, n0, e),
                        T::newton(c1, n1, e),
                        T::newton(c2, n2, e),
                    ];
                    now = map3(acc, T::from_acc);
                    if last {
                        break;
                    }
                    extra += 1;
                    e = T::len_err(now);
                }
                self.acc = copy3(&acc);
                return copy3_avr(&now);
            }
        }
        match T::normalize3(now) {
            Some((unit, _)) => {
                self.set(unit);
                unit
            }
            None => {
                self.set(prev);
                prev
            }
        }
    }
}

/// The largest component a vector may have for a Newton step on its length (the step
/// itself needs `| |R|² − 1 | ≤ 1/2`): its exact length error then fits the accumulator of
/// every format, and every format holds it (the narrowest range is ±4).
const fn newton_range<T: Scalar>() -> Value<T> {
    match Value::from_f64(1.22) {
        Some(v) => v,
        None => Value::saturating_int(1), // unreachable: every format holds 1.22
    }
}

/// Every component of `v` within `±limit` (and finite: `<=` is false for NaN): what a
/// stage's filtered vector must satisfy to keep its meaning.
#[inline]
pub(crate) fn within<T: Scalar>(v: [T; 3], limit: Value<T>) -> bool {
    let lim = limit.get();
    let [x, y, z] = v;
    x.abs_s() <= lim && y.abs_s() <= lim && z.abs_s() <= lim
}

/// `a − b`, per component.
#[inline]
pub(crate) fn sub3<T: Scalar>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [a[0].sub_s(b[0]), a[1].sub_s(b[1]), a[2].sub_s(b[2])]
}

/// `a × b`.
#[inline]
#[cfg_attr(target_arch = "avr", optimize(speed))]
pub(crate) fn cross<T: Scalar>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    let ([a0, a1, a2], [b0, b1, b2]) = (a, b);
    [
        T::mul_sub(a1, b2, a2, b1),
        T::mul_sub(a2, b0, a0, b2),
        T::mul_sub(a0, b1, a1, b0),
    ]
}

/// `a · b`.
#[inline]
pub(crate) fn dot<T: Scalar>(a: [T; 3], b: [T; 3]) -> T {
    T::dot3(a, b)
}

/// Turns an accumulated vector `v` (whose rounded value is `now`) fixed in the earth frame
/// as the sensor turns by `w` over a step `T`: `v + k1·(v×ω/2) + k2·(v×ω/2)×(ω·T)`. With
/// `k1 = 2T`, `k2 = T` this is the turn to second order, `v + v×d + ½(v×d)×d` with
/// `d = ω·T` (`dv/dt = −ω × v`). `ω/2` keeps `|v×ω/2|` inside a ±8 format for any `ω` it
/// can hold; the second term is formed from `v×ω`, not `v×d` (a few LSB at slow rates), to
/// keep its precision; without it the part of `v` across `ω` would grow by `|d|²/2` per
/// step and tilt the vector.
#[inline]
#[cfg_attr(target_arch = "avr", optimize(speed))]
pub(crate) fn turn<T: Scalar>(
    v: [T::Acc; 3],
    now: [T; 3],
    w: &Turn<T>,
    k1: AccCoef<T>,
    k2: AccCoef<T>,
) -> [T::Acc; 3] {
    let [f0, f1, f2] = cross(now, w.half); // v × ω/2
    let [s0, s1, s2] = cross([f0, f1, f2], w.step);
    let [v0, v1, v2] = v;
    [
        T::acc_mul_coef(T::acc_mul_coef(v0, f0, k1), s0, k2),
        T::acc_mul_coef(T::acc_mul_coef(v1, f1, k1), s1, k2),
        T::acc_mul_coef(T::acc_mul_coef(v2, f2, k1), s2, k2),
    ]
}

/// `|magnitude|` with the sign of `sign_of` (+ for zero).
#[inline]
pub(crate) fn with_sign<T: Scalar>(magnitude: T, sign_of: T) -> T {
    if sign_of < T::ZERO {
        magnitude.neg_s()
    } else {
        magnitude
    }
}

/// `acos(c)` for `c` in `[−1, 1]`, radians, as `atan2(√(1 − c²), c)`.
pub fn acos<T: Scalar>(c: T) -> T {
    T::atan2(T::ONE.sub_s(c.mul_s(c)).sqrt(), c)
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::format;

    /// Each flag method reads its own bit, and only it; `Debug` names every flag.
    #[test]
    fn output_flags_are_distinct_bits() {
        let read = |o: &Output<f32>| {
            [
                o.fallback(),
                o.accel_rejected(),
                o.accel_gated(),
                o.gyro_rejected(),
                o.initialized(),
                o.recovered(),
                o.accel_over_range(),
                o.gyro_over_range(),
                o.bias_calibrated(),
                o.accel_recovering(),
                o.at_rest(),
            ]
        };
        let bits = [
            FALLBACK,
            ACCEL_REJECTED,
            ACCEL_GATED,
            GYRO_REJECTED,
            INITIALIZED,
            RECOVERED,
            ACCEL_OVER_RANGE,
            GYRO_OVER_RANGE,
            BIAS_CALIBRATED,
            ACCEL_RECOVERING,
            AT_REST,
        ];
        for (i, &bit) in bits.iter().enumerate() {
            let o = Output {
                rest: [0.0f32; 3],
                accel_norm: 1.0,
                flags: bit,
            };
            let on = read(&o);
            for (j, &v) in on.iter().enumerate() {
                assert_eq!(v, i == j, "bit {i}, method {j}");
            }
        }
        let all = Output {
            rest: [0.0f32; 3],
            accel_norm: 1.0,
            flags: bits.iter().fold(0, |a, b| a | b),
        };
        assert!(read(&all).iter().all(|&v| v));
        let text = format!("{all:?}");
        for name in [
            "fallback: true",
            "accel_rejected: true",
            "accel_gated: true",
            "gyro_rejected: true",
            "initialized: true",
            "recovered: true",
            "accel_over_range: true",
            "gyro_over_range: true",
            "bias_calibrated: true",
            "accel_recovering: true",
            "at_rest: true",
        ] {
            assert!(text.contains(name), "{name} in {text}");
        }
    }
}
