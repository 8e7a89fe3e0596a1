//! The time step `T` of one update, s: a constant rate, a value in the numeric type, or
//! timer ticks that change every step, all without floating point on the target.
//!
//! A [`TimeStep`] is held as a coefficient with more precision than the numeric type (a
//! 16-bit format cannot hold 1/285 s to better than 2 %; its coefficient holds it to
//! 3e-5), and every per-step coefficient of the filter is a per-second coefficient times
//! the step: one integer multiply when the step changes, none when it does not.
//!
//! ```
//! use inclino::fixed::types::I6F10;
//! use inclino::{TickClock, TimeStep};
//!
//! const DT: TimeStep<I6F10> = match TimeStep::from_hz(100) { Ok(t) => t, Err(_) => panic!() };
//! const CLOCK: TickClock<I6F10> = match TickClock::new(1_000_000) { Ok(c) => c, Err(_) => panic!() };
//! let dt = CLOCK.step(10_000)?; // 10,000 µs of a 1 MHz timer: 0.01 s
//! assert!((dt.seconds() - DT.seconds()).abs() < 1e-6);
//! # Ok::<(), inclino::ConfigError>(())
//! ```

use crate::error::ConfigError;
use crate::scalar::{Coef, Scalar};

/// A validated time step, s (> 0 and ≤ [`TimeStep::MAX_SECONDS`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TimeStep<T: Scalar> {
    pub(crate) coef: Coef<T>,
}

impl<T: Scalar> TimeStep<T> {
    /// The longest step accepted, s.
    pub const MAX_SECONDS: f64 = 1.0;

    /// A time step of `seconds` (finite, > 0, ≤ [`Self::MAX_SECONDS`]). Floating point: call it
    /// in a `const` on a chip without an FPU (it is then evaluated by the compiler).
    pub const fn from_seconds(seconds: f64) -> Result<Self, ConfigError> {
        if !(seconds.is_finite() && seconds > 0.0 && seconds <= Self::MAX_SECONDS) {
            return Err(ConfigError::TimeStep);
        }
        match Coef::from_f64(seconds) {
            Some(coef) if !coef.is_zero() => Ok(TimeStep { coef }),
            _ => Err(ConfigError::TimeStep),
        }
    }

    /// The step of a sample rate, `1/hz` s (`hz` ≥ 1), in integer arithmetic.
    pub const fn from_hz(hz: u32) -> Result<Self, ConfigError> {
        match Coef::from_ratio(1, hz) {
            Some(coef) if hz > 0 && !coef.is_zero() => Ok(TimeStep { coef }),
            _ => Err(ConfigError::TimeStep),
        }
    }

    /// A step given in the numeric type, s (> 0 and ≤ 1 s): no floating point for a Q format.
    #[inline]
    pub fn from_value(seconds: T) -> Result<Self, ConfigError> {
        let ok = seconds.is_finite() && seconds > T::ZERO && seconds <= T::ONE;
        let coef = Coef::from_value(seconds);
        if ok && coef.is_positive() {
            Ok(TimeStep { coef })
        } else {
            Err(ConfigError::TimeStep)
        }
    }

    /// The step as a coefficient (what the modes multiply rates by).
    #[inline]
    pub fn coef(&self) -> Coef<T> {
        self.coef
    }

    /// The step, s (for host code and reports: floating point).
    pub fn seconds(&self) -> f64 {
        self.coef.to_f64()
    }
}

/// A timer: turns a count of ticks into a [`TimeStep`] by one integer multiply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TickClock<T: Scalar> {
    per_tick: Coef<T>,
    max_ticks: u32,
}

impl<T: Scalar> TickClock<T> {
    /// The fastest timer accepted, ticks per second (2^31 − 1: every count of up to a second
    /// then fits 31 bits).
    pub const MAX_TICKS_PER_SECOND: u32 = i32::MAX as u32;

    /// A timer running at `ticks_per_second` (1 to [`Self::MAX_TICKS_PER_SECOND`]), in
    /// integer arithmetic.
    pub const fn new(ticks_per_second: u32) -> Result<Self, ConfigError> {
        if ticks_per_second > Self::MAX_TICKS_PER_SECOND {
            return Err(ConfigError::TimeStep);
        }
        match Coef::from_ratio(1, ticks_per_second) {
            Some(per_tick) if ticks_per_second > 0 => Ok(TickClock {
                per_tick,
                max_ticks: ticks_per_second, // MAX_SECONDS = 1 s
            }),
            _ => Err(ConfigError::TimeStep),
        }
    }

    /// The step of `ticks` timer ticks: an error for 0 ticks or more than
    /// [`TimeStep::MAX_SECONDS`]. Integer arithmetic only for a Q format.
    #[inline]
    pub fn step(&self, ticks: u32) -> Result<TimeStep<T>, ConfigError> {
        if ticks == 0 || ticks > self.max_ticks {
            return Err(ConfigError::TimeStep);
        }
        let coef = self.per_tick.mul_ticks(ticks);
        if coef.is_positive() {
            Ok(TimeStep { coef })
        } else {
            Err(ConfigError::TimeStep)
        }
    }
}
