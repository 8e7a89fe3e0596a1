//! Writes every scenario of the suite as a CSV file `<name>.csv` into a directory.
//!
//! Run: `cargo run --release -p inclino-sim --example export -- DIR [--full]`. The files have
//! BROAD's column layout (accelerometer in m/s², gyroscope in rad/s, truth quaternion and up
//! vector, moving flag); with `--full` the extra truth columns follow (saturation flags, true
//! body rate in rad/s, gyroscope bias in rad/s).

use std::error::Error;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn Error>> {
    let mut dir = None;
    let mut full = false;
    for arg in std::env::args().skip(1) {
        if arg == "--full" {
            full = true;
        } else if dir.is_none() {
            dir = Some(PathBuf::from(arg));
        } else {
            return Err(format!("unexpected argument {arg:?}").into());
        }
    }
    let dir = dir.ok_or("usage: export DIR [--full]")?;
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for scenario in inclino_sim::scenarios::all() {
        let rec = scenario.generate();
        let path = dir.join(format!("{}.csv", scenario.name));
        let file = File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut out = BufWriter::new(file);
        if full {
            rec.write_csv(&mut out)?;
        } else {
            rec.write_broad_csv(&mut out)?;
        }
        out.flush()?;
        println!(
            "{} ({} samples, {} Hz)",
            path.display(),
            rec.len(),
            rec.rate_hz
        );
    }
    Ok(())
}
