//! Error types: configuration errors (found once, at set-up) and reading errors
//! (a raw sample outside what the sensor can produce).
//!
//! Both implement [`core::error::Error`] and [`core::fmt::Display`] without any
//! feature; with the `defmt` feature they implement `defmt::Format`, with the
//! `serde` feature `serde::Serialize` and `serde::Deserialize`.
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
///
/// New variants may be added in minor releases, so a `match` on it needs a
/// wildcard arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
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
    /// A time constant (`time_constant_s`, `accel_lpf`) is not finite and > 0.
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
    /// A bias-tracking setting is out of its range (see
    /// [`BiasTracking`](crate::stages::BiasTracking)).
    BiasTracking,
    /// A sensor full scale is not finite and > 0.
    SensorRange,
    /// The constants are finite but do not fit the numeric type.
    NotRepresentable,
}

impl ConfigError {
    /// What is wrong, in one line: the text [`Display`](fmt::Display) writes.
    ///
    /// A `const fn`, so a configuration checked in a `const` item can report its
    /// error at compile time:
    ///
    /// ```
    /// use inclino::ConfigError;
    ///
    /// const fn check(w_gyro: f64) -> Result<f64, ConfigError> {
    ///     if w_gyro >= 0.0 && w_gyro < f64::INFINITY {
    ///         Ok(w_gyro)
    ///     } else {
    ///         Err(ConfigError::WGyro)
    ///     }
    /// }
    /// // An invalid value here stops the build with the message.
    /// const W_GYRO: f64 = match check(10.0) {
    ///     Ok(w) => w,
    ///     Err(e) => panic!("{}", e.message()),
    /// };
    /// assert_eq!(W_GYRO, 10.0);
    /// assert_eq!(ConfigError::WGyro.message(), "w_gyro must be finite and >= 0");
    /// ```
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
            ConfigError::BiasTracking => {
                "bias-tracking settings must be finite and > 0 (rest time >= 0)"
            }
            ConfigError::SensorRange => "sensor full scales must be finite and > 0",
            ConfigError::NotRepresentable => "constants do not fit the numeric type",
        }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

impl core::error::Error for ConfigError {}

/// A raw reading the configured sensor cannot produce.
///
/// New variants may be added in minor releases, so a `match` on it needs a
/// wildcard arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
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

impl core::error::Error for ReadingError {}

#[cfg(test)]
mod tests {
    extern crate std;

    use super::{ConfigError, ReadingError};
    use core::error::Error;
    use std::string::ToString;
    use std::vec::Vec;

    const CONFIG_ERRORS: [ConfigError; 14] = [
        ConfigError::WGyro,
        ConfigError::RzThreshold,
        ConfigError::TimeStep,
        ConfigError::AxisIndex,
        ConfigError::TimeConstant,
        ConfigError::AccelGate,
        ConfigError::GyroBias,
        ConfigError::BitDepth,
        ConfigError::Vref,
        ConfigError::ZeroLevel,
        ConfigError::Sensitivity,
        ConfigError::BiasTracking,
        ConfigError::SensorRange,
        ConfigError::NotRepresentable,
    ];
    const READING_ERRORS: [ReadingError; 2] =
        [ReadingError::AboveFullScale, ReadingError::BelowRange];

    /// Position in `CONFIG_ERRORS`; the exhaustive match stops the build when a
    /// variant is added and the list is not.
    fn config_index(e: ConfigError) -> usize {
        match e {
            ConfigError::WGyro => 0,
            ConfigError::RzThreshold => 1,
            ConfigError::TimeStep => 2,
            ConfigError::AxisIndex => 3,
            ConfigError::TimeConstant => 4,
            ConfigError::AccelGate => 5,
            ConfigError::GyroBias => 6,
            ConfigError::BitDepth => 7,
            ConfigError::Vref => 8,
            ConfigError::ZeroLevel => 9,
            ConfigError::Sensitivity => 10,
            ConfigError::BiasTracking => 11,
            ConfigError::SensorRange => 12,
            ConfigError::NotRepresentable => 13,
        }
    }

    fn reading_index(e: ReadingError) -> usize {
        match e {
            ReadingError::AboveFullScale => 0,
            ReadingError::BelowRange => 1,
        }
    }

    #[test]
    fn the_lists_hold_every_variant_once() {
        for (k, e) in CONFIG_ERRORS.into_iter().enumerate() {
            assert_eq!(config_index(e), k);
        }
        for (k, e) in READING_ERRORS.into_iter().enumerate() {
            assert_eq!(reading_index(e), k);
        }
    }

    #[test]
    fn display_writes_the_message() {
        for e in CONFIG_ERRORS {
            assert_eq!(e.to_string(), e.message());
        }
    }

    #[test]
    fn messages_are_distinct_one_line_texts() {
        let config: Vec<&str> = CONFIG_ERRORS.iter().map(ConfigError::message).collect();
        let reading: Vec<std::string::String> =
            READING_ERRORS.iter().map(ToString::to_string).collect();
        let all: Vec<&str> = config
            .iter()
            .copied()
            .chain(reading.iter().map(std::string::String::as_str))
            .collect();
        for (k, m) in all.iter().enumerate() {
            assert!(!m.is_empty() && !m.contains('\n'), "{m:?}");
            assert!(!m.ends_with('.') && m.trim() == *m, "{m:?}");
            assert!(
                all[k + 1..].iter().all(|other| other != m),
                "repeated: {m:?}"
            );
        }
    }

    #[test]
    fn message_is_usable_in_const_context() {
        const MESSAGE: &str = ConfigError::TimeStep.message();
        const LEN: usize = ConfigError::NotRepresentable.message().len();
        assert_eq!(MESSAGE, "time step must be finite, > 0 s and <= 1 s");
        assert_eq!(LEN, "constants do not fit the numeric type".len());
    }

    #[test]
    fn both_are_core_errors_without_a_source() {
        let errors: Vec<&dyn Error> = CONFIG_ERRORS
            .iter()
            .map(|e| e as &dyn Error)
            .chain(READING_ERRORS.iter().map(|e| e as &dyn Error))
            .collect();
        for e in errors {
            assert!(e.source().is_none());
            assert!(!e.to_string().is_empty());
        }
        // `?` converts them into a boxed error in std code.
        fn fails() -> Result<(), std::boxed::Box<dyn Error + Send + Sync>> {
            Err(ReadingError::BelowRange)?
        }
        let boxed = fails().unwrap_err();
        assert_eq!(boxed.to_string(), "reading below the sensor's range");
        assert_eq!(
            boxed.downcast_ref::<ReadingError>(),
            Some(&ReadingError::BelowRange)
        );
    }

    /// The variant names are the serialized form (a unit variant from a string).
    #[cfg(feature = "serde")]
    #[test]
    fn serde_reads_the_variant_names() {
        use serde::de::value::{Error as DeError, StrDeserializer};
        use serde::Deserialize;
        for (name, e) in [
            ("WGyro", ConfigError::WGyro),
            ("TimeStep", ConfigError::TimeStep),
        ] {
            let read = ConfigError::deserialize(StrDeserializer::<DeError>::new(name));
            assert_eq!(read, Ok(e));
        }
        let read = ReadingError::deserialize(StrDeserializer::<DeError>::new("BelowRange"));
        assert_eq!(read, Ok(ReadingError::BelowRange));
        assert!(ConfigError::deserialize(StrDeserializer::<DeError>::new("Nope")).is_err());
    }
}
