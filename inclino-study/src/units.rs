//! Raw counts to physical units through the library's conversion (`inclino::units`), so the
//! study reads raw recordings exactly as firmware using the library would.

use inclino::units::{Converter, DigitalChannel, G, RAD_PER_DEG};

/// A converter for one signed digital channel of `bits` bits, `per_unit` counts per unit
/// (counts per g for an accelerometer, per deg/s for a gyroscope), zero offset 0, giving g
/// (`gyro = false`) or rad/s (`gyro = true`).
pub fn channel(bits: u8, per_unit: f64, gyro: bool) -> Result<Converter<f64>, String> {
    let ch = DigitalChannel {
        bits,
        counts_per_unit: per_unit,
        zero_counts: 0.0,
        invert: false,
    };
    Converter::<f64>::digital(&ch, if gyro { RAD_PER_DEG } else { G })
        .map_err(|e| format!("raw-count conversion: {e}"))
}

/// Converts one cell of raw counts (an integer).
pub fn convert_cell(conv: &Converter<f64>, cell: &str) -> Result<f64, String> {
    let n: i32 = cell
        .parse()
        .map_err(|_| format!("{cell:?} is not an integer count"))?;
    conv.convert(n).map_err(|e| format!("{n} counts: {e}"))
}
