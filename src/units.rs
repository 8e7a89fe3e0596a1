//! Raw readings to physical units (the article's Eq. 2 and Eq. 3).
//!
//! A [`Converter`] is built once from a channel description, which is validated
//! then; after that a reading costs one multiply-add in the numeric type's
//! coefficient format (for Q formats: integer only, no division, no float), and
//! a range check of the raw counts.
//!
//! * Analog sensor behind an N-bit ADC ([`AnalogChannel`]):
//!   `value = invert · (counts · vref / (2^N − 1) − zero_level) / sensitivity · output_per_unit`.
//! * Digital sensor with signed N-bit counts ([`DigitalChannel`]):
//!   `value = invert · (counts − zero_counts) / counts_per_unit · output_per_unit`.
//!
//! `output_per_unit` converts the sensor's unit into the unit the estimator
//! takes: [`G`] (1.0) for an accelerometer in g, [`RAD_PER_DEG`] for a gyroscope
//! specified in deg/s whose output must be rad/s.

use crate::error::{ConfigError, ReadingError};
use crate::scalar::{CountCoef, Scalar};

/// Output factor for an accelerometer whose sensitivity is given per g: values in g.
pub const G: f64 = 1.0;
/// Output factor for a gyroscope whose sensitivity is given per deg/s: values in rad/s.
pub const RAD_PER_DEG: f64 = core::f64::consts::PI / 180.0;

/// One analog sensor channel read through an ADC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalogChannel {
    /// ADC resolution in bits, 1..=24 (full scale `2^N − 1` counts).
    pub adc_bits: u8,
    /// ADC reference voltage, V.
    pub vref_v: f64,
    /// Sensor output at zero input (zero-g or zero-rate level), V; within `[0, vref]`.
    pub zero_level_v: f64,
    /// Sensitivity in V per unit (V/g, or V/(deg/s)); > 0.
    pub sensitivity_v_per_unit: f64,
    /// Negate the result (the article's `InvertAxz` = −1).
    pub invert: bool,
}

/// One channel of a digital sensor that reports signed two's-complement counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DigitalChannel {
    /// Width of the signed count, 2..=32 bits (16 for most MEMS sensors).
    pub bits: u8,
    /// Counts per unit (counts per g, or counts per deg/s); > 0.
    pub counts_per_unit: f64,
    /// Reading at zero input (offset), counts.
    pub zero_counts: f64,
    /// Negate the result.
    pub invert: bool,
}

/// Converts raw counts of one channel to a value of `T` (unit chosen by
/// `output_per_unit`). Out-of-range values of `T` saturate.
#[derive(Clone, Copy, Debug)]
pub struct Converter<T: Scalar> {
    coef: CountCoef<T>,
    min_count: i32,
    max_count: i32,
}

const fn positive_finite(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

impl<T: Scalar> Converter<T> {
    /// A converter for an analog channel behind an ADC (Eq. 2, Eq. 3).
    pub const fn analog(ch: &AnalogChannel, output_per_unit: f64) -> Result<Self, ConfigError> {
        if ch.adc_bits < 1 || ch.adc_bits > 24 {
            return Err(ConfigError::BitDepth);
        }
        if !positive_finite(ch.vref_v) {
            return Err(ConfigError::Vref);
        }
        if !ch.zero_level_v.is_finite() || ch.zero_level_v < 0.0 || ch.zero_level_v > ch.vref_v {
            return Err(ConfigError::ZeroLevel);
        }
        if !positive_finite(ch.sensitivity_v_per_unit) || !positive_finite(output_per_unit) {
            return Err(ConfigError::Sensitivity);
        }
        let full_scale = ((1u32 << ch.adc_bits) - 1) as f64;
        let sign = if ch.invert { -1.0 } else { 1.0 };
        let per_volt = sign * output_per_unit / ch.sensitivity_v_per_unit;
        let k = ch.vref_v / full_scale * per_volt;
        let b = -ch.zero_level_v * per_volt;
        match CountCoef::from_f64(k, b) {
            Some(coef) => Ok(Converter {
                coef,
                min_count: 0,
                max_count: full_scale as i32,
            }),
            None => Err(ConfigError::NotRepresentable),
        }
    }

    /// A converter for a digital sensor's signed counts.
    pub const fn digital(ch: &DigitalChannel, output_per_unit: f64) -> Result<Self, ConfigError> {
        if ch.bits < 2 || ch.bits > 32 {
            return Err(ConfigError::BitDepth);
        }
        if !positive_finite(ch.counts_per_unit) || !positive_finite(output_per_unit) {
            return Err(ConfigError::Sensitivity);
        }
        let max_count = (((1u64 << (ch.bits - 1)) - 1) as i64) as i32;
        let min_count = (-(1i64 << (ch.bits - 1))) as i32;
        if !ch.zero_counts.is_finite()
            || ch.zero_counts < min_count as f64
            || ch.zero_counts > max_count as f64
        {
            return Err(ConfigError::ZeroLevel);
        }
        let sign = if ch.invert { -1.0 } else { 1.0 };
        let k = sign * output_per_unit / ch.counts_per_unit;
        match CountCoef::from_f64(k, -ch.zero_counts * k) {
            Some(coef) => Ok(Converter {
                coef,
                min_count,
                max_count,
            }),
            None => Err(ConfigError::NotRepresentable),
        }
    }

    /// Converts one reading; counts outside the sensor's range are an error.
    #[inline]
    pub fn convert(&self, counts: impl Into<i32>) -> Result<T, ReadingError> {
        let counts = counts.into();
        if counts > self.max_count {
            Err(ReadingError::AboveFullScale)
        } else if counts < self.min_count {
            Err(ReadingError::BelowRange)
        } else {
            Ok(self.coef.apply(counts))
        }
    }

    /// Converts one reading, clamping counts outside the sensor's range to it.
    #[inline]
    pub fn convert_clamped(&self, counts: impl Into<i32>) -> T {
        let counts = counts.into();
        // min ≤ max by construction; written out, not `clamp`, so no assertion is linked.
        let c = if counts > self.max_count {
            self.max_count
        } else if counts < self.min_count {
            self.min_count
        } else {
            counts
        };
        self.coef.apply(c)
    }
}

/// Three converters, one per axis, for a 3-axis sensor.
#[derive(Clone, Copy, Debug)]
pub struct Converter3<T: Scalar> {
    /// The x, y and z channels.
    pub axes: [Converter<T>; 3],
}

impl<T: Scalar> Converter3<T> {
    /// Converts a 3-axis reading; any channel out of range is an error.
    pub fn convert(&self, counts: [i32; 3]) -> Result<[T; 3], ReadingError> {
        Ok([
            self.axes[0].convert(counts[0])?,
            self.axes[1].convert(counts[1])?,
            self.axes[2].convert(counts[2])?,
        ])
    }
}
