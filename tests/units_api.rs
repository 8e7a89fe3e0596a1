//! The three-axis converter, the `DigitalChannel` presets and the scale constants.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use fixed::types::{I16F16, I4F12};
use inclino::units::{
    Converter, Converter3, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S, SCALE_G_TO_G,
    STANDARD_GRAVITY_M_PER_S2,
};
use inclino::{ConfigError, ReadingError};

/// Built in `const` items: every constructor is a `const fn`.
const ACC: Converter3<I16F16> = inclino::const_ok!(Converter3::digital(
    &DigitalChannel::accel_4g(),
    SCALE_G_TO_G
));
const GYR_X: Converter<I16F16> = inclino::const_ok!(Converter::digital(
    &DigitalChannel::gyro_2000dps(),
    SCALE_DEG_PER_S_TO_RAD_PER_S
));
const GYR: Converter3<I16F16> = Converter3::new(
    GYR_X,
    inclino::const_ok!(Converter::digital(
        &DigitalChannel {
            invert: true,
            ..DigitalChannel::gyro_2000dps()
        },
        SCALE_DEG_PER_S_TO_RAD_PER_S
    )),
    GYR_X,
);

#[test]
fn presets_are_the_data_sheet_figures() {
    let want = [
        (DigitalChannel::accel_2g(), 16384.0),
        (DigitalChannel::accel_4g(), 8192.0),
        (DigitalChannel::accel_8g(), 4096.0),
        (DigitalChannel::accel_16g(), 2048.0),
        (DigitalChannel::gyro_250dps(), 131.0),
        (DigitalChannel::gyro_500dps(), 65.5),
        (DigitalChannel::gyro_1000dps(), 32.8),
        (DigitalChannel::gyro_2000dps(), 16.4),
    ];
    for (ch, cpu) in want {
        assert_eq!(
            ch,
            DigitalChannel {
                bits: 16,
                counts_per_unit: cpu,
                zero_counts: 0.0,
                invert: false
            }
        );
    }
    // Full scale of each accelerometer preset: i16::MAX counts is just under ±N g.
    for (ch, g) in [
        (DigitalChannel::accel_2g(), 2.0),
        (DigitalChannel::accel_4g(), 4.0),
        (DigitalChannel::accel_8g(), 8.0),
        (DigitalChannel::accel_16g(), 16.0),
    ] {
        let c = Converter::<f64>::digital(&ch, SCALE_G_TO_G).unwrap();
        assert_eq!(c.convert(i16::MIN).unwrap(), -g);
        assert!((c.convert(i16::MAX).unwrap() - g).abs() < g / 16384.0);
    }
}

#[test]
fn three_axes_from_i16() {
    // 8192 counts/g: exact in I16F16.
    let g = ACC.convert([8192i16, -4096, 0]).unwrap();
    assert_eq!(g, [I16F16::ONE, I16F16::from_num(-0.5), I16F16::ZERO]);
    // Also i32 and u8 counts (anything `Into<i32>`).
    assert_eq!(ACC.convert([8192i32, 0, 0]).unwrap()[0], I16F16::ONE);
    assert_eq!(ACC.convert([0u8, 0, 0]).unwrap(), [I16F16::ZERO; 3]);
    // The y channel of GYR is inverted; 16.4 counts per deg/s, in rad/s.
    let w = GYR
        .convert([164i16, 164, -164])
        .unwrap()
        .map(|x| x.to_num::<f64>());
    let ten = 10f64.to_radians();
    for (got, want) in w.iter().zip([ten, -ten, -ten]) {
        assert!(
            (got - want).abs() <= 0.5 / 65536.0 + 2f64.powi(-31) * 164.0,
            "{got} vs {want}"
        );
    }
    // Out of the 16-bit range: an error, or clamped.
    assert_eq!(
        ACC.convert([0, 40_000, 0]),
        Err(ReadingError::AboveFullScale)
    );
    assert_eq!(ACC.convert([0, 0, -40_000]), Err(ReadingError::BelowRange));
    let c = ACC.convert_clamped([40_000, -40_000, 8192]);
    assert_eq!(
        c,
        [
            I16F16::from_num(32767.0 / 8192.0),
            I16F16::from_num(-4),
            I16F16::ONE
        ]
    );
    assert_eq!(
        ACC.convert_clamped([1i16, 2, 3]),
        ACC.convert([1i16, 2, 3]).unwrap()
    );
}

#[test]
fn saturates_where_the_format_is_narrow() {
    // ±16 g does not fit I4F12 (±8): the value saturates, the counts stay valid.
    let c = Converter3::<I4F12>::digital(&DigitalChannel::accel_16g(), SCALE_G_TO_G).unwrap();
    assert_eq!(
        c.convert([i16::MAX, i16::MIN, 2048]).unwrap(),
        [I4F12::MAX, I4F12::MIN, I4F12::ONE]
    );
    // A zero scale is rejected, as for one channel.
    assert_eq!(
        Converter3::<I4F12>::digital(&DigitalChannel::accel_2g(), 0.0).err(),
        Some(ConfigError::Sensitivity)
    );
}

#[test]
#[allow(deprecated)]
fn scale_names() {
    assert_eq!(SCALE_G_TO_G, 1.0);
    assert_eq!(SCALE_DEG_PER_S_TO_RAD_PER_S, core::f64::consts::PI / 180.0);
    assert_eq!(STANDARD_GRAVITY_M_PER_S2, 9.80665);
    // The old names are the same values.
    assert_eq!(inclino::units::G, SCALE_G_TO_G);
    assert_eq!(inclino::units::RAD_PER_DEG, SCALE_DEG_PER_S_TO_RAD_PER_S);
}
