//! Raw counts to units: the article's worked examples and the configuration errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fixed::types::{I16F16, I4F12, I4F28};
use inclino::scalar::Format;
use inclino::units::{
    AnalogChannel, Converter, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S, SCALE_G_TO_G,
};
use inclino::{ConfigError, ReadingError, Scalar};

const ACC: AnalogChannel = AnalogChannel {
    adc_bits: 10,
    vref_v: 3.3,
    zero_level_v: 1.65,
    sensitivity_v_per_unit: 0.4785,
    invert: false,
};
const GYRO: AnalogChannel = AnalogChannel {
    adc_bits: 10,
    vref_v: 3.3,
    zero_level_v: 1.23,
    sensitivity_v_per_unit: 0.002,
    invert: false,
};

/// Eq. 2 / Eq. 3 evaluated literally in f64.
fn eq2(adc: i32, ch: &AnalogChannel) -> f64 {
    let sign = if ch.invert { -1.0 } else { 1.0 };
    sign * (adc as f64 * ch.vref_v / 1023.0 - ch.zero_level_v) / ch.sensitivity_v_per_unit
}

/// The conversion in `T` is within its error budget of Eq. 2 for every count of
/// the 10-bit ADC. Budget: half an LSB for the final rounding, plus the
/// coefficient's rounding: the slope has a 31-bit mantissa, so `counts · k` (before
/// the offset cancels most of it) carries a relative error of at most 2^-31;
/// floats: one ulp of each of `counts · k`, the offset and the result (k, b, the
/// product and the sum are each rounded once).
fn check_all_counts<T: Scalar>(ch: &AnalogChannel, out_per_unit: f64, lsb: f64) {
    let conv = Converter::<T>::analog(ch, out_per_unit).unwrap();
    let k = ch.vref_v / 1023.0 / ch.sensitivity_v_per_unit * out_per_unit;
    let b = ch.zero_level_v / ch.sensitivity_v_per_unit * out_per_unit;
    for adc in 0..=1023 {
        let want = eq2(adc, ch) * out_per_unit;
        let got = conv.convert(adc).unwrap().to_f64();
        let nk = (adc as f64 * k).abs();
        let tol = if matches!(T::FORMAT, Format::Fixed { .. }) {
            0.5 * lsb + 2f64.powi(-31) * nk + 1e-12
        } else {
            lsb * (nk + b.abs() + want.abs())
        };
        let name = core::any::type_name::<T>();
        assert!((got - want).abs() <= tol, "{name} {adc}: {got} vs {want}");
    }
}

#[test]
fn article_accelerometer_example() {
    // ADC 586/630/561 at 10 bits, 3.3 V, 1.65 V, 0.4785 V/g -> about 0.50/0.79/0.33 g.
    let conv = Converter::<f64>::analog(&ACC, SCALE_G_TO_G).unwrap();
    let g: Vec<f64> = [586, 630, 561]
        .iter()
        .map(|&c| conv.convert(c).unwrap())
        .collect();
    for (v, want) in g.iter().zip([0.50, 0.79, 0.33]) {
        assert!((v - want).abs() < 0.01, "{v} vs about {want}");
    }
    check_all_counts::<f64>(&ACC, SCALE_G_TO_G, f64::EPSILON);
    check_all_counts::<f32>(&ACC, SCALE_G_TO_G, f32::EPSILON as f64);
    check_all_counts::<I16F16>(&ACC, SCALE_G_TO_G, 1.0 / 65536.0);
    check_all_counts::<I4F28>(&ACC, SCALE_G_TO_G, 1.0 / (1u64 << 28) as f64);
    check_all_counts::<I4F12>(&ACC, SCALE_G_TO_G, 1.0 / 4096.0);
}

#[test]
fn article_gyro_example() {
    // 571 -> about 306 deg/s, 323 -> about -94 deg/s (zero-rate 1.23 V, 2 mV/deg/s).
    let dps = Converter::<f64>::analog(&GYRO, 1.0).unwrap();
    assert!((dps.convert(571).unwrap() - 306.0).abs() < 0.5);
    assert!((dps.convert(323).unwrap() - -94.0).abs() < 0.5);
    let rad = Converter::<I16F16>::analog(&GYRO, SCALE_DEG_PER_S_TO_RAD_PER_S).unwrap();
    let r = rad.convert(571).unwrap().to_f64();
    assert!((r - eq2(571, &GYRO) * SCALE_DEG_PER_S_TO_RAD_PER_S).abs() < 1.0 / 65536.0);
    // Inverted channel: the article's InvertAxz = -1.
    let inv = AnalogChannel {
        invert: true,
        ..GYRO
    };
    let conv = Converter::<f64>::analog(&inv, 1.0).unwrap();
    assert!((conv.convert(571).unwrap() + 306.0).abs() < 0.5);
    check_all_counts::<I16F16>(&GYRO, 1.0, 1.0 / 65536.0);
    // In rad/s the offset (-10.7 rad/s) does not fit I4F12, but the results near
    // zero rate do: the offset lives in the coefficient, not in the format.
    let q = Converter::<I4F12>::analog(&GYRO, SCALE_DEG_PER_S_TO_RAD_PER_S).unwrap();
    let zero_adc = (1.23 / 3.3 * 1023.0_f64).round() as i32;
    let got = q.convert(zero_adc).unwrap().to_f64();
    assert!(
        (got - eq2(zero_adc, &GYRO) * SCALE_DEG_PER_S_TO_RAD_PER_S).abs() <= 0.5 / 4096.0 + 1e-9
    );
}

#[test]
fn adc_counts_out_of_range_are_errors() {
    let conv = Converter::<I16F16>::analog(&ACC, SCALE_G_TO_G).unwrap();
    assert_eq!(conv.convert(1024), Err(ReadingError::AboveFullScale));
    assert_eq!(conv.convert(-1), Err(ReadingError::BelowRange));
    assert_eq!(conv.convert_clamped(5000), conv.convert(1023).unwrap());
    assert!(conv.convert(1023).is_ok() && conv.convert(0).is_ok());
}

#[test]
fn bad_configuration_is_rejected() {
    let bad = |ch: AnalogChannel| Converter::<f32>::analog(&ch, SCALE_G_TO_G).err();
    assert_eq!(
        bad(AnalogChannel { adc_bits: 0, ..ACC }),
        Some(ConfigError::BitDepth)
    );
    assert_eq!(
        bad(AnalogChannel {
            adc_bits: 25,
            ..ACC
        }),
        Some(ConfigError::BitDepth)
    );
    assert_eq!(
        bad(AnalogChannel { vref_v: 0.0, ..ACC }),
        Some(ConfigError::Vref)
    );
    assert_eq!(
        bad(AnalogChannel {
            vref_v: f64::NAN,
            ..ACC
        }),
        Some(ConfigError::Vref)
    );
    assert_eq!(
        bad(AnalogChannel {
            zero_level_v: 4.0,
            ..ACC
        }),
        Some(ConfigError::ZeroLevel)
    );
    assert_eq!(
        bad(AnalogChannel {
            zero_level_v: f64::INFINITY,
            ..ACC
        }),
        Some(ConfigError::ZeroLevel)
    );
    assert_eq!(
        bad(AnalogChannel {
            sensitivity_v_per_unit: 0.0,
            ..ACC
        }),
        Some(ConfigError::Sensitivity)
    );
    assert_eq!(
        bad(AnalogChannel {
            sensitivity_v_per_unit: -0.3,
            ..ACC
        }),
        Some(ConfigError::Sensitivity)
    );
    assert_eq!(
        Converter::<f32>::analog(&ACC, f64::NAN).err(),
        Some(ConfigError::Sensitivity)
    );
    let dig = DigitalChannel {
        bits: 16,
        counts_per_unit: 2048.0,
        zero_counts: 0.0,
        invert: false,
    };
    let badd = |ch: DigitalChannel| Converter::<I4F12>::digital(&ch, SCALE_G_TO_G).err();
    assert_eq!(
        badd(DigitalChannel { bits: 1, ..dig }),
        Some(ConfigError::BitDepth)
    );
    assert_eq!(
        badd(DigitalChannel { bits: 33, ..dig }),
        Some(ConfigError::BitDepth)
    );
    assert_eq!(
        badd(DigitalChannel {
            counts_per_unit: 0.0,
            ..dig
        }),
        Some(ConfigError::Sensitivity)
    );
    assert_eq!(
        badd(DigitalChannel {
            zero_counts: 40000.0,
            ..dig
        }),
        Some(ConfigError::ZeroLevel)
    );
    assert_eq!(
        badd(DigitalChannel {
            zero_counts: f64::NAN,
            ..dig
        }),
        Some(ConfigError::ZeroLevel)
    );
    // A full-scale that no Q format can scale to is reported, not wrapped.
    let tiny = DigitalChannel {
        counts_per_unit: 1e-30,
        ..dig
    };
    assert_eq!(
        Converter::<I16F16>::digital(&tiny, SCALE_G_TO_G).err(),
        Some(ConfigError::NotRepresentable)
    );
}

#[test]
fn digital_counts_with_offset_and_invert() {
    // imucal's sensor: about 2048 counts per g, 16.4 counts per deg/s, 16-bit.
    let acc = DigitalChannel {
        bits: 16,
        counts_per_unit: 2048.0,
        zero_counts: 20.0,
        invert: false,
    };
    let conv = Converter::<I4F12>::digital(&acc, SCALE_G_TO_G).unwrap();
    assert_eq!(conv.convert(2068).unwrap().to_f64(), 1.0);
    assert_eq!(conv.convert(-2028).unwrap().to_f64(), -1.0);
    assert_eq!(conv.convert(32768), Err(ReadingError::AboveFullScale));
    assert_eq!(conv.convert(-32769), Err(ReadingError::BelowRange));
    // -32768 counts is -16 g: saturates at I4F12's minimum, -8 g.
    assert_eq!(conv.convert(-32768).unwrap(), I4F12::MIN);
    let gyr = DigitalChannel {
        bits: 16,
        counts_per_unit: 16.4,
        zero_counts: -3.0,
        invert: true,
    };
    let conv = Converter::<f64>::digital(&gyr, SCALE_DEG_PER_S_TO_RAD_PER_S).unwrap();
    let want = -(164.0 + 3.0) / 16.4 * SCALE_DEG_PER_S_TO_RAD_PER_S;
    assert!((conv.convert(164).unwrap() - want).abs() < 1e-12);
    let q = Converter::<I16F16>::digital(&gyr, SCALE_DEG_PER_S_TO_RAD_PER_S).unwrap();
    for c in -32768..=32767 {
        let want = -(c as f64 + 3.0) / 16.4 * SCALE_DEG_PER_S_TO_RAD_PER_S;
        let got = q.convert(c).unwrap().to_f64();
        assert!((got - want).abs() <= 0.5 / 65536.0 + 1e-12, "{c}");
    }
}
