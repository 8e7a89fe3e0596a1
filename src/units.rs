//! Raw readings to physical units (the article's Eq. 2 and Eq. 3).
//!
//! A [`Converter`] is built once from a channel description, which is validated
//! then; after that a reading costs one multiply-add in the numeric type's
//! coefficient format (for Q formats: integer only, no division, no float), and
//! a range check of the raw counts.
//!
//! * Analog sensor behind an N-bit ADC ([`AnalogChannel`]):
//!   `value = invert · (counts · vref / (2^N − 1) − zero_level) / sensitivity · scale`.
//! * Digital sensor with signed N-bit counts ([`DigitalChannel`]):
//!   `value = invert · (counts − zero_counts) / counts_per_unit · scale`.
//!
//! `scale` converts the sensor's unit into the unit the estimator takes:
//! [`SCALE_G_TO_G`] (1.0: the accelerometer's unit is already g) and
//! [`SCALE_DEG_PER_S_TO_RAD_PER_S`] (π/180: a gyroscope specified per deg/s, whose
//! output the estimator takes in rad/s). [`DigitalChannel`] has presets for the common
//! full-scale ranges of 16-bit sensors, and a [`Converter3`] converts the three axes of
//! one sensor:
//!
//! ```
//! use inclino::fixed::types::I16F16;
//! use inclino::units::{Converter3, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S, SCALE_G_TO_G};
//!
//! // ±2 g (16384 counts/g) and ±250 deg/s (131 counts per deg/s), built at compile time.
//! const ACC: Converter3<I16F16> =
//!     inclino::const_ok!(Converter3::digital(&DigitalChannel::accel_2g(), SCALE_G_TO_G));
//! const GYR: Converter3<I16F16> = inclino::const_ok!(Converter3::digital(
//!     &DigitalChannel::gyro_250dps(),
//!     SCALE_DEG_PER_S_TO_RAD_PER_S
//! ));
//!
//! let accel = ACC.convert([0i16, 8192, 16384])?; // g
//! assert_eq!(accel, [I16F16::ZERO, I16F16::from_num(0.5), I16F16::ONE]);
//! let gyro = GYR.convert_clamped([131i16, 0, -131]); // rad/s
//! assert!((gyro[0].to_num::<f64>() - 1f64.to_radians()).abs() < 1e-4);
//! # Ok::<(), inclino::ReadingError>(())
//! ```

use crate::error::{ConfigError, ReadingError};
use crate::scalar::{CountCoef, Format, Scalar, ShortCount};

/// Scale for an accelerometer whose sensitivity is given per g, to values in g:
/// 1.0 (dimensionless; not the standard gravity, see [`STANDARD_GRAVITY_M_PER_S2`]).
pub const SCALE_G_TO_G: f64 = 1.0;
/// Scale for a gyroscope whose sensitivity is given per deg/s, to values in rad/s:
/// π/180 (rad per degree).
pub const SCALE_DEG_PER_S_TO_RAD_PER_S: f64 = core::f64::consts::PI / 180.0;
/// Standard gravity, m/s² per g (9.80665): to report accelerations in g (what the
/// estimator takes and returns) in m/s².
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.80665;

/// The old name of [`SCALE_G_TO_G`] (1.0, not 9.80665).
#[deprecated(note = "renamed SCALE_G_TO_G: the value is 1.0, not the standard gravity")]
pub const G: f64 = SCALE_G_TO_G;
/// The old name of [`SCALE_DEG_PER_S_TO_RAD_PER_S`].
#[deprecated(note = "renamed SCALE_DEG_PER_S_TO_RAD_PER_S")]
pub const RAD_PER_DEG: f64 = SCALE_DEG_PER_S_TO_RAD_PER_S;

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

/// Presets for 16-bit sensors with the nominal sensitivities of the MPU-6050 and ICM-20948
/// data sheets (most 16-bit MEMS sensors use the same figures): no offset, not inverted.
/// Accelerometers: counts per g; gyroscopes: counts per deg/s (convert with
/// [`SCALE_DEG_PER_S_TO_RAD_PER_S`]). Change a field for another sensor, for example
/// `DigitalChannel { zero_counts: 12.0, ..DigitalChannel::accel_2g() }`.
impl DigitalChannel {
    const fn sixteen_bit(counts_per_unit: f64) -> Self {
        DigitalChannel {
            bits: 16,
            counts_per_unit,
            zero_counts: 0.0,
            invert: false,
        }
    }
    /// Accelerometer, ±2 g full scale: 16384 counts/g.
    pub const fn accel_2g() -> Self {
        Self::sixteen_bit(16384.0)
    }
    /// Accelerometer, ±4 g full scale: 8192 counts/g.
    pub const fn accel_4g() -> Self {
        Self::sixteen_bit(8192.0)
    }
    /// Accelerometer, ±8 g full scale: 4096 counts/g.
    pub const fn accel_8g() -> Self {
        Self::sixteen_bit(4096.0)
    }
    /// Accelerometer, ±16 g full scale: 2048 counts/g.
    pub const fn accel_16g() -> Self {
        Self::sixteen_bit(2048.0)
    }
    /// Gyroscope, ±250 deg/s full scale: 131 counts per deg/s.
    pub const fn gyro_250dps() -> Self {
        Self::sixteen_bit(131.0)
    }
    /// Gyroscope, ±500 deg/s full scale: 65.5 counts per deg/s.
    pub const fn gyro_500dps() -> Self {
        Self::sixteen_bit(65.5)
    }
    /// Gyroscope, ±1000 deg/s full scale: 32.8 counts per deg/s.
    pub const fn gyro_1000dps() -> Self {
        Self::sixteen_bit(32.8)
    }
    /// Gyroscope, ±2000 deg/s full scale: 16.4 counts per deg/s.
    pub const fn gyro_2000dps() -> Self {
        Self::sixteen_bit(16.4)
    }
}

/// Converts raw counts of one channel to a value of `T` (unit chosen by the
/// constructor's `scale`). Out-of-range values of `T` saturate.
///
/// With counts of at most 16 bits (the sensor presets, ADCs up to 15 bits) a reading costs
/// two 16 × 16 → 32 multiplies: with 32-bit adds in a 16-bit format, summed in 64 bits in a
/// 32-bit one; wider counts take one 64-bit product. Built in a `const` item, the forms it
/// does not use are not linked. The same bits in every form.
#[derive(Clone, Copy, Debug)]
pub struct Converter<T: Scalar> {
    conversion: Conversion<T>,
    min_count: i32,
    max_count: i32,
}

/// A channel's conversion, in the cheapest of three forms that fits: 16/32-bit arithmetic
/// (a 16-bit format and counts within `i16`: [`CountCoef::short`]), two 16-bit products
/// summed in 64 bits (counts within `i16`), or the general 64-bit product. One form is
/// stored, so a converter is a tag larger in RAM than the general form alone.
#[derive(Clone, Copy, Debug)]
enum Conversion<T: Scalar> {
    Short(ShortCount),
    /// A fixed-point format (32-bit, or 16-bit where [`ShortCount`] does not fit) and
    /// counts within `i16`: the product from two 16 × 16 → 32 multiplies.
    Narrow(CountCoef<T>),
    General(CountCoef<T>),
}

const fn positive_finite(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

impl<T: Scalar> Converter<T> {
    /// A converter for an analog channel behind an ADC (Eq. 2, Eq. 3); `output_per_unit`:
    /// the scale from the sensor's unit to the output's ([`SCALE_G_TO_G`],
    /// [`SCALE_DEG_PER_S_TO_RAD_PER_S`]), > 0.
    pub const fn analog(ch: &AnalogChannel, output_per_unit: f64) -> Result<Self, ConfigError> {
        match Self::analog_parts(ch, output_per_unit) {
            Ok((coef, min_count, max_count)) => Ok(Self::from_parts(coef, min_count, max_count)),
            Err(e) => Err(e),
        }
    }

    /// [`Converter::analog`]'s general coefficient and count range.
    const fn analog_parts(
        ch: &AnalogChannel,
        output_per_unit: f64,
    ) -> Result<(CountCoef<T>, i32, i32), ConfigError> {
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
            Some(coef) => Ok((coef, 0, full_scale as i32)),
            None => Err(ConfigError::NotRepresentable),
        }
    }

    /// A converter for a digital sensor's signed counts; `output_per_unit`: the scale from
    /// the sensor's unit to the output's ([`SCALE_G_TO_G`], [`SCALE_DEG_PER_S_TO_RAD_PER_S`]),
    /// > 0.
    pub const fn digital(ch: &DigitalChannel, output_per_unit: f64) -> Result<Self, ConfigError> {
        match Self::digital_parts(ch, output_per_unit) {
            Ok((coef, min_count, max_count)) => Ok(Self::from_parts(coef, min_count, max_count)),
            Err(e) => Err(e),
        }
    }

    /// [`Converter::digital`]'s general coefficient and count range.
    const fn digital_parts(
        ch: &DigitalChannel,
        output_per_unit: f64,
    ) -> Result<(CountCoef<T>, i32, i32), ConfigError> {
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
            Some(coef) => Ok((coef, min_count, max_count)),
            None => Err(ConfigError::NotRepresentable),
        }
    }

    /// The converter of `coef` for counts in `min_count..=max_count`, in its short form
    /// where that fits.
    const fn from_parts(coef: CountCoef<T>, min_count: i32, max_count: i32) -> Self {
        Converter {
            conversion: match coef.short(min_count, max_count) {
                Some(s) => Conversion::Short(s),
                None if matches!(T::FORMAT, Format::Fixed { .. })
                    && min_count >= i16::MIN as i32
                    && max_count <= i16::MAX as i32 =>
                {
                    Conversion::Narrow(coef)
                }
                None => Conversion::General(coef),
            },
            min_count,
            max_count,
        }
    }

    /// Converts one reading; counts outside the sensor's range are an error.
    #[inline(always)]
    pub fn convert(&self, counts: impl Into<i32>) -> Result<T, ReadingError> {
        let counts = counts.into();
        if counts > self.max_count {
            Err(ReadingError::AboveFullScale)
        } else if counts < self.min_count {
            Err(ReadingError::BelowRange)
        } else {
            Ok(self.apply(counts))
        }
    }

    /// `counts` (within the sensor's range) converted: by the 32-bit form where it fits.
    #[inline(always)]
    fn apply(&self, counts: i32) -> T {
        match self.conversion {
            // Within `min_count..=max_count`, inside `i16` for the short form.
            Conversion::Short(s) => T::from_raw(s.apply(counts as i16) as i64),
            Conversion::Narrow(c) => c.apply_i16(counts as i16),
            Conversion::General(c) => c.apply(counts),
        }
    }

    /// Converts one reading, clamping counts outside the sensor's range to it.
    #[inline(always)]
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
        self.apply(c)
    }
}

/// Three converters, one per axis, for a 3-axis sensor.
#[derive(Clone, Copy, Debug)]
pub struct Converter3<T: Scalar> {
    /// The x, y and z channels.
    pub axes: [Converter<T>; 3],
}

impl<T: Scalar> Converter3<T> {
    /// The converters of the x, y and z channels.
    pub const fn new(x: Converter<T>, y: Converter<T>, z: Converter<T>) -> Self {
        Converter3 { axes: [x, y, z] }
    }

    /// The same digital channel on all three axes ([`Converter::digital`]), `scale` as there.
    pub const fn digital(ch: &DigitalChannel, scale: f64) -> Result<Self, ConfigError> {
        match Converter::digital(ch, scale) {
            Ok(c) => Ok(Converter3 { axes: [c, c, c] }),
            Err(e) => Err(e),
        }
    }

    /// The same analog channel on all three axes ([`Converter::analog`]), `scale` as there.
    pub const fn analog(ch: &AnalogChannel, scale: f64) -> Result<Self, ConfigError> {
        match Converter::analog(ch, scale) {
            Ok(c) => Ok(Converter3 { axes: [c, c, c] }),
            Err(e) => Err(e),
        }
    }

    /// Converts a 3-axis reading `[x, y, z]` of counts (`i16`, `i32`, ...); any channel out
    /// of range is an error.
    #[inline(always)]
    pub fn convert<C: Into<i32>>(&self, counts: [C; 3]) -> Result<[T; 3], ReadingError> {
        let [cx, cy, cz] = counts;
        let [ax, ay, az] = &self.axes;
        Ok([ax.convert(cx)?, ay.convert(cy)?, az.convert(cz)?])
    }

    /// Converts a 3-axis reading `[x, y, z]` of counts, clamping each channel's counts to
    /// its range ([`Converter::convert_clamped`]).
    #[inline(always)]
    pub fn convert_clamped<C: Into<i32>>(&self, counts: [C; 3]) -> [T; 3] {
        let [cx, cy, cz] = counts;
        let [ax, ay, az] = &self.axes;
        [
            ax.convert_clamped(cx),
            ay.convert_clamped(cy),
            az.convert_clamped(cz),
        ]
    }
}

#[cfg(test)]
mod tests {
    //! The 32-bit form of a 16-bit format's conversion against the 64-bit general form.
    use super::*;
    use fixed::types::{I3F13, I4F12, I6F10, I8F8};

    /// Every count of the channel's range: where the short form is taken, it gives the
    /// general form's bits. Returns whether it was taken.
    fn same_bits<T: Scalar>(parts: Result<(CountCoef<T>, i32, i32), ConfigError>) -> bool {
        let (coef, min, max) = parts.unwrap();
        let c = Converter::from_parts(coef, min, max);
        for n in min..=max {
            assert_eq!(c.apply(n), coef.apply(n), "{n}: {c:?}");
        }
        short(&c)
    }

    fn short<T: Scalar>(c: &Converter<T>) -> bool {
        matches!(c.conversion, Conversion::Short(_))
    }

    /// The sensor presets at their own scales, with and without an offset: the short form
    /// must be taken for each (the case it is for), and give the general bits; other
    /// channels and scales give the general bits either way.
    fn channels<T: Scalar>() {
        let g = SCALE_G_TO_G;
        let rad = SCALE_DEG_PER_S_TO_RAD_PER_S;
        let presets = [
            (DigitalChannel::accel_2g(), g),
            (DigitalChannel::accel_4g(), g),
            (DigitalChannel::accel_8g(), g),
            (DigitalChannel::accel_16g(), g),
            (DigitalChannel::gyro_250dps(), rad),
            (DigitalChannel::gyro_500dps(), rad),
            (DigitalChannel::gyro_1000dps(), rad),
            (DigitalChannel::gyro_2000dps(), rad),
        ];
        for (ch, scale) in presets {
            for (zero_counts, invert) in [(0.0, false), (-1234.5, true), (321.0, false)] {
                let ch = DigitalChannel {
                    zero_counts,
                    invert,
                    ..ch
                };
                let parts = Converter::<T>::digital_parts(&ch, scale);
                assert!(same_bits(parts), "short form not taken: {ch:?}");
            }
        }
        let others = [
            DigitalChannel {
                zero_counts: 32767.0, // an offset at the full scale
                ..DigitalChannel::accel_2g()
            },
            DigitalChannel {
                bits: 12,
                counts_per_unit: 3.3,
                zero_counts: 17.0,
                invert: false,
            },
        ];
        // The largest sums: a mantissa near −2^31 (inverted, scale 1.99) and an offset of
        // −2^15 counts, so that `n · hi` and the bias each approach 2^30 (beyond the
        // short form's bias bound: the general form must be taken).
        let edge = DigitalChannel {
            zero_counts: -32768.0,
            invert: true,
            ..DigitalChannel::accel_2g()
        };
        // A coefficient so small (2^−18 LSB per count in I8F8) that the rounding term of the
        // bias alone reaches 2^31 units of the short form.
        let tiny = DigitalChannel {
            counts_per_unit: 6.7e7,
            ..DigitalChannel::accel_2g()
        };
        // A coefficient so large (2^15.6 LSB per count in I6F10) that the shift is below 16.
        let huge = DigitalChannel {
            counts_per_unit: 0.02,
            ..DigitalChannel::accel_2g()
        };
        for ch in others.into_iter().chain([edge, tiny, huge]) {
            for scale in [g, rad, 1.99, 1000.0] {
                let parts = Converter::<T>::digital_parts(&ch, scale);
                if parts.is_ok() {
                    same_bits(parts);
                }
            }
        }
        // 10- and 12-bit ADCs take the short form; a 24-bit one (counts beyond i16) the
        // general one.
        let adc = |adc_bits| AnalogChannel {
            adc_bits,
            vref_v: 3.3,
            zero_level_v: 1.65,
            sensitivity_v_per_unit: 0.3,
            invert: false,
        };
        for bits in [10, 12] {
            let parts = Converter::<T>::analog_parts(&adc(bits), g);
            assert!(same_bits(parts), "short form not taken: {bits}-bit ADC");
        }
        let wide = Converter::<T>::analog(&adc(24), g).unwrap();
        assert!(matches!(wide.conversion, Conversion::General(_)));
    }

    /// 32-bit formats: the narrow form (counts within `i16`) for every count of the sensor
    /// presets, with offsets, gives the general form's bits.
    fn wide_channels<T: Scalar>() {
        let presets = [
            (DigitalChannel::accel_2g(), SCALE_G_TO_G),
            (DigitalChannel::accel_16g(), SCALE_G_TO_G),
            (DigitalChannel::gyro_250dps(), SCALE_DEG_PER_S_TO_RAD_PER_S),
            (DigitalChannel::gyro_2000dps(), SCALE_DEG_PER_S_TO_RAD_PER_S),
        ];
        for (ch, scale) in presets {
            for (zero_counts, invert) in [(0.0, false), (-32768.0, true), (321.0, false)] {
                let ch = DigitalChannel {
                    zero_counts,
                    invert,
                    ..ch
                };
                let (coef, min, max) = Converter::<T>::digital_parts(&ch, scale).unwrap();
                let c = Converter::from_parts(coef, min, max);
                assert!(matches!(c.conversion, Conversion::Narrow(_)), "{ch:?}");
                for n in min..=max {
                    assert_eq!(c.apply(n), coef.apply(n), "{n}: {c:?}");
                }
            }
        }
    }

    #[test]
    fn sixteen_bit_short_conversion_gives_the_general_bits() {
        channels::<I8F8>();
        channels::<I6F10>();
        channels::<I4F12>();
        channels::<I3F13>();
        wide_channels::<fixed::types::I16F16>();
        wide_channels::<fixed::types::I8F24>();
        wide_channels::<fixed::types::I4F28>();
        // 32-bit formats take the narrow form, floats the general one.
        let wide = Converter::<fixed::types::I16F16>::digital(&DigitalChannel::accel_2g(), 1.0);
        assert!(!short(&wide.unwrap()));
        let float = Converter::<f32>::digital(&DigitalChannel::accel_2g(), 1.0);
        assert!(!short(&float.unwrap()));
    }
}
