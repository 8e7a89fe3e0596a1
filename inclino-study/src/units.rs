//! Raw counts to physical units through the library's conversion (`inclino::units`), so the
//! study reads raw recordings exactly as firmware using the library would.

use inclino::units::{Converter, DigitalChannel, SCALE_DEG_PER_S_TO_RAD_PER_S, SCALE_G_TO_G};
use inclino::Scalar;

/// A converter to `T` for one signed digital channel of `bits` bits, `per_unit` counts per
/// unit (counts per g for an accelerometer, per deg/s for a gyroscope), zero offset 0, giving
/// g (`gyro = false`) or rad/s (`gyro = true`).
pub fn channel<T: Scalar>(bits: u8, per_unit: f64, gyro: bool) -> Result<Converter<T>, String> {
    let ch = DigitalChannel {
        bits,
        counts_per_unit: per_unit,
        zero_counts: 0.0,
        invert: false,
    };
    Converter::<T>::digital(
        &ch,
        if gyro {
            SCALE_DEG_PER_S_TO_RAD_PER_S
        } else {
            SCALE_G_TO_G
        },
    )
    .map_err(|e| format!("raw-count conversion: {e}"))
}

/// Parses a count: an integer, also when written with a zero fraction ("-2052.0").
pub fn parse_count(cell: &str) -> Option<i32> {
    cell.parse::<i32>().ok().or_else(|| {
        let v: f64 = cell.parse().ok()?;
        (v.fract() == 0.0 && v >= i32::MIN as f64 && v <= i32::MAX as f64).then_some(v as i32)
    })
}

/// Converts one cell of raw counts (an integer): the value and the count.
pub fn convert_cell(conv: &Converter<f64>, cell: &str) -> Result<(f64, i32), String> {
    let n: i32 = parse_count(cell).ok_or_else(|| format!("{cell:?} is not an integer count"))?;
    conv.convert(n)
        .map(|v| (v, n))
        .map_err(|e| format!("{n} counts: {e}"))
}
