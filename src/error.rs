//! Error types: configuration errors (found once, at set-up) and reading errors
//! (a raw sample outside what the sensor can produce).
//!
//! ```
//! use inclino::{ConfigError, TimeStep};
//!
//! let err = TimeStep::<f32>::from_seconds(-1.0).unwrap_err();
//! assert_eq!(err, ConfigError::TimeStep);
//! assert!(!err.message().is_empty()); // also `Display`
//! ```

use core::fmt;

/// A configuration value that cannot work. Returned once, at set-up; after that
/// the hot path cannot fail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigError {
    /// `w_gyro` is negative, NaN or infinite (it must be a finite value ≥ 0).
    WGyro,
    /// `rz_threshold` is outside `[0, 1)` or not finite.
    RzThreshold,
    /// The time step is not finite, ≤ 0 s, or longer than [`crate::TimeStep::MAX_SECONDS`]
    /// (or a tick count of 0, or a tick rate of 0).
    TimeStep,
    /// A gyro channel index of the axis map is not 0, 1 or 2.
    AxisIndex,
    /// A time constant (`time_constant_s`, `accel_lpf_s`) is not finite and > 0.
    TimeConstant,
    /// The acceleration gate is not finite and > 0.
    AccelGate,
    /// A gyro-bias setting is negative or not finite (thresholds must be > 0).
    GyroBias,
    /// The ADC or sensor bit depth is outside 1..=24 (ADC) or 2..=32 (digital).
    BitDepth,
    /// The ADC reference voltage is not finite and > 0.
    Vref,
    /// The zero level (zero-g or zero-rate voltage, or zero counts) is not finite,
    /// or outside the ADC's voltage range.
    ZeroLevel,
    /// The sensitivity (V per unit, counts per unit) or the output factor is zero,
    /// negative or not finite.
    Sensitivity,
    /// The constants are finite but do not fit the numeric type.
    NotRepresentable,
}

impl ConfigError {
    /// What is wrong, in one line (usable in a `const` block: see [`crate::const_ok`]).
    pub const fn message(&self) -> &'static str {
        match self {
            ConfigError::WGyro => "w_gyro must be finite and >= 0",
            ConfigError::RzThreshold => "rz_threshold must be finite and in [0, 1)",
            ConfigError::TimeStep => "time step must be finite, > 0 s and <= 1 s",
            ConfigError::AxisIndex => "gyro channel index must be 0, 1 or 2",
            ConfigError::TimeConstant => "time constants must be finite and > 0 s",
            ConfigError::AccelGate => "acceleration gate must be finite and > 0 g",
            ConfigError::GyroBias => "gyro-bias settings must be finite, thresholds > 0",
            ConfigError::BitDepth => "bit depth out of range (ADC 1..=24, digital 2..=32)",
            ConfigError::Vref => "ADC reference voltage must be finite and > 0",
            ConfigError::ZeroLevel => "zero level must be finite and within the ADC range",
            ConfigError::Sensitivity => "sensitivity and output factor must be finite and > 0",
            ConfigError::NotRepresentable => "constants do not fit the numeric type",
        }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

/// A raw reading the configured sensor cannot produce.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReadingError {
    /// Counts above the full scale (`2^N − 1` for an N-bit ADC, `2^(N−1) − 1` for
    /// an N-bit signed digital sensor).
    AboveFullScale,
    /// Counts below the range (negative for an ADC, below `−2^(N−1)` for a digital sensor).
    BelowRange,
}

impl fmt::Display for ReadingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ReadingError::AboveFullScale => "reading above the sensor's full scale",
            ReadingError::BelowRange => "reading below the sensor's range",
        })
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ConfigError {}
#[cfg(feature = "std")]
impl std::error::Error for ReadingError {}
