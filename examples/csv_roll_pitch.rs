//! Roll and pitch from a CSV of accelerometer (g) and gyroscope (rad/s) readings.
//!
//! ```text
//! cargo run --example csv_roll_pitch [file.csv]
//! ```
//!
//! Reads `t_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s[,...]` (a header
//! line, then one sample per line; further columns are ignored), default
//! `examples/data/rocking.csv` (a synthetic recording, see `examples/data/README.md`), runs
//! the f64 tuned preset (`presets::recommended()` where the crate has it) and prints
//! `t_s,roll_deg,pitch_deg`. When the file has `roll_deg,pitch_deg` truth columns (as
//! `rocking.csv` has), the largest deviation from them goes to stderr.

use inclino::{presets, TimeStep};
use std::process::ExitCode;

const DEFAULT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/rocking.csv");

fn run() -> Result<(), String> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| DEFAULT.to_string());
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or("empty file")?
        .split(',')
        .map(str::trim)
        .collect();
    let truth = match (
        header.iter().position(|&h| h == "roll_deg"),
        header.iter().position(|&h| h == "pitch_deg"),
    ) {
        (Some(r), Some(p)) => Some((r, p)),
        _ => None,
    };

    let mut est = presets::tuned::<f64>().map_err(|e| e.message())?;
    let mut prev_t: Option<f64> = None;
    let mut worst = [0.0f64; 2];
    println!("t_s,roll_deg,pitch_deg");
    for (n, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let row = n + 2;
        let v: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{path}:{row}: {e}"))?;
        if v.len() < 7 {
            return Err(format!(
                "{path}:{row}: 7 columns expected, {} found",
                v.len()
            ));
        }
        let t = v[0];
        // The first sample initializes the estimate; its step only needs to be valid.
        let dt_s = prev_t.map_or(0.01, |p| t - p);
        let dt = TimeStep::from_seconds(dt_s)
            .map_err(|e| format!("{path}:{row}: time step {dt_s} s: {}", e.message()))?;
        prev_t = Some(t);
        est.update([v[1], v[2], v[3]], [v[4], v[5], v[6]], dt);
        let [roll, pitch] = est.roll_pitch().map(f64::to_degrees);
        println!("{t:.3},{roll:.3},{pitch:.3}");
        if let Some((r, p)) = truth {
            if let (Some(tr), Some(tp)) = (v.get(r), v.get(p)) {
                worst[0] = worst[0].max((roll - tr).abs());
                worst[1] = worst[1].max((pitch - tp).abs());
            }
        }
    }
    if truth.is_some() {
        eprintln!(
            "largest deviation from the truth columns: roll {:.3} deg, pitch {:.3} deg",
            worst[0], worst[1]
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("csv_roll_pitch: {e}");
            ExitCode::FAILURE
        }
    }
}
