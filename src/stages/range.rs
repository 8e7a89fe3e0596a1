//! The sensors' full scales: flags for readings that reach them (a clipped reading is not the
//! quantity it stands for), and rejection of a clipped accelerometer sample.
//!
//! The estimator takes readings in g and rad/s, not counts, so it cannot know the sensor's
//! range: this stage is told. A reading is over range when a component reaches
//! [`OVER_RANGE_FRACTION`] of its full scale, or of the largest value the numeric type holds,
//! whichever is smaller (a Q format that cannot hold the rate saturates it silently).

use super::{Gate, Screen, Verdict};
use crate::error::ConfigError;
use crate::scalar::{Format, Scalar, Value};

/// The fraction of a full scale at which a reading counts as over range: a clipped reading
/// sits at the full scale, and a digital sensor's largest count is one LSB below its nominal
/// range (32,767 of 32,768).
pub const OVER_RANGE_FRACTION: f64 = 0.99;

/// The settings of [`RangeCheck`]: the sensors' full scales.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorRange {
    /// The accelerometer's full scale, g (> 0; ±16 g: 16).
    pub accel_full_scale_g: f64,
    /// The gyro's full scale, rad/s (> 0; ±2000 deg/s: 34.9).
    pub gyro_full_scale_rad_s: f64,
}

impl SensorRange {
    /// ±16 g and ±2000 deg/s (34.9 rad/s), the widest ranges of common MEMS parts.
    pub const DEFAULT: SensorRange = SensorRange {
        accel_full_scale_g: 16.0,
        gyro_full_scale_rad_s: 2000.0 * (core::f64::consts::PI / 180.0),
    };
}

impl Default for SensorRange {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The range check: the two thresholds in `T`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RangeCheck<T> {
    accel: Value<T>,
    gyro: Value<T>,
}

const fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// `OVER_RANGE_FRACTION · min(full_scale, the largest value of T)`.
const fn threshold<T: Scalar>(full_scale: f64) -> Option<Value<T>> {
    let type_max = match T::FORMAT {
        Format::Fixed { bits, frac } => {
            crate::scalar::pow2(bits as i32 - 1 - frac as i32) - crate::scalar::pow2(-(frac as i32))
        }
        Format::F32 => f32::MAX as f64,
        Format::F64 => f64::MAX,
    };
    let limit = if full_scale < type_max {
        full_scale
    } else {
        type_max
    };
    Value::from_f64(limit * OVER_RANGE_FRACTION)
}

impl<T: Scalar> RangeCheck<T> {
    /// The check for full scales `s`: [`ConfigError::SensorRange`] when one is not finite
    /// and > 0.
    pub const fn new(s: SensorRange) -> Result<Self, ConfigError> {
        if !(positive(s.accel_full_scale_g) && positive(s.gyro_full_scale_rad_s)) {
            return Err(ConfigError::SensorRange);
        }
        match (
            threshold::<T>(s.accel_full_scale_g),
            threshold::<T>(s.gyro_full_scale_rad_s),
        ) {
            (Some(accel), Some(gyro)) => Ok(RangeCheck { accel, gyro }),
            _ => Err(ConfigError::NotRepresentable),
        }
    }

    #[inline]
    fn over(v: [T; 3], lim: T) -> bool {
        let [x, y, z] = v;
        // `>=` is false for NaN: a NaN reading is rejected by the estimator, not flagged here.
        x.abs_s() >= lim || y.abs_s() >= lim || z.abs_s() >= lim
    }
}

impl<T: Scalar> Gate<T> for RangeCheck<T> {
    fn rejects(&self, _: T) -> bool {
        false
    }
    /// Rejects an accelerometer sample that is over range.
    fn screen(&mut self, s: &Screen<'_, T>) -> Verdict {
        Verdict {
            rejected: Self::over(s.accel, self.accel.get()),
            recovering: false,
        }
    }
    fn over_range(&self, accel: [T; 3], gyro: [T; 3]) -> [bool; 2] {
        [
            Self::over(accel, self.accel.get()),
            Self::over(gyro, self.gyro.get()),
        ]
    }
}
