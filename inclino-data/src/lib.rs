//! The facts about inclino's recordings that the library's tests, the accuracy study and the
//! MCU harness all need, in one place: BROAD's sample rate and the gravity its m/s² go
//! through, the list of the shared BROAD trials, a reader of BROAD's CSV layout whose errors
//! name the file and the line, and the seeded generator the benchmarks and tests draw their
//! inputs from.
//!
//! Std only, and independent of `inclino`, so that any crate of the workspace (or a build
//! script) can depend on it.
//!
//! Data: BROAD, the Berlin Robust Orientation Estimation Assessment Dataset: D. Laidig,
//! M. Caruso, A. Cereatti, T. Seel, "BROAD—A Benchmark for Robust Inertial Orientation
//! Estimation", Data 6(7):72, 2021, doi:10.3390/data6070072, CC-BY-4.0 ([`BROAD_ATTRIBUTION`]).

mod broad;
mod lcg;

pub use broad::{
    find_broad_dir, is_broad_header, parse_broad, read_broad, read_broad_from, read_sensors,
    read_sensors_from, shared_trials, BroadRow, SensorRow,
};
pub use lcg::Lcg;

/// BROAD's sample rate in Hz, as the dataset's description gives it (`t_s` is sample index /
/// this rate).
pub const BROAD_RATE_HZ: f64 = 285.714;

/// BROAD's sample period in s (1 / [`BROAD_RATE_HZ`]).
pub const BROAD_DT_S: f64 = 1.0 / BROAD_RATE_HZ;

/// Standard gravity in m/s² (CGPM 1901): BROAD's accelerometer in m/s² divided by this is in g.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The five BROAD trials shared with the project (`shared/data/broad`), in the order of its
/// README: slow rotation, fast rotation with breaks, tapping, fast translation, magnet.
pub const BROAD_TRIALS: [&str; 5] = [
    "01_undisturbed_slow_rotation_A.csv",
    "08_undisturbed_fast_rotation_with_breaks_A.csv",
    "24_disturbed_tapping_A.csv",
    "15_undisturbed_fast_translation_A.csv",
    "28_disturbed_stationary_magnet_A.csv",
];

/// The columns of a BROAD CSV file, in order.
pub const BROAD_HEADER: [&str; 15] = [
    "t_s", "acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z", "gt_qw", "gt_qx", "gt_qy",
    "gt_qz", "gt_up_x", "gt_up_y", "gt_up_z", "moving",
];

/// The attribution that travels with every use of BROAD data.
pub const BROAD_ATTRIBUTION: &str = "BROAD, the Berlin Robust Orientation Estimation \
Assessment Dataset: D. Laidig, M. Caruso, A. Cereatti, T. Seel, \"BROAD—A Benchmark for \
Robust Inertial Orientation Estimation\", Data 6(7):72, 2021, doi:10.3390/data6070072, \
CC-BY-4.0.";

/// An input error, naming the file and, where it concerns one, the line (1-based, the header
/// is line 1). Shown as `FILE:LINE: what is wrong`, or `FILE: what is wrong`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}{}: {message}", line_suffix(.line))]
pub struct Error {
    /// The file (or a name such as `embedded`).
    pub file: String,
    /// The 1-based line, if the error concerns one.
    pub line: Option<u64>,
    /// What is wrong.
    pub message: String,
}

fn line_suffix(line: &Option<u64>) -> String {
    line.map_or(String::new(), |l| format!(":{l}"))
}

impl Error {
    /// An error at `line` of `file` (`None`: the file as a whole).
    pub fn new(file: &str, line: Option<u64>, message: impl Into<String>) -> Error {
        Error {
            file: file.to_owned(),
            line,
            message: message.into(),
        }
    }

    /// A `csv` error of `file`, at the line the reader was on.
    pub fn from_csv(file: &str, e: &csv::Error) -> Error {
        let line = e.position().map(csv::Position::line);
        let message = match e.kind() {
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => format!("expected {expected_len} cells, found {len}"),
            csv::ErrorKind::Deserialize { err, .. } => err.to_string(),
            _ => e.to_string(),
        };
        Error::new(file, line, message)
    }
}

/// Parses one cell that must hold a finite number: an empty cell, text, NaN or an infinity is
/// an error naming the column.
pub fn finite_cell(cell: &str, column: &str) -> Result<f64, String> {
    let c = cell.trim();
    if c.is_empty() {
        return Err(format!("column {column:?}: empty cell"));
    }
    match c.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("column {column:?}: {c:?} is not a finite number")),
        Err(_) => Err(format!("column {column:?}: {c:?} is not a number")),
    }
}

/// Checks that time stamps strictly increase, row by row: `push` returns an error message for a
/// time that goes backwards or repeats the previous one.
#[derive(Clone, Copy, Debug, Default)]
pub struct TimeOrder {
    last: Option<f64>,
}

impl TimeOrder {
    /// Takes the next time stamp (s).
    pub fn push(&mut self, t: f64) -> Result<(), String> {
        if let Some(prev) = self.last {
            if t == prev {
                return Err(format!("time {t} s repeats the previous row's"));
            }
            if t < prev {
                return Err(format!(
                    "time goes backwards: {t} s after {prev} s on the previous row"
                ));
            }
        }
        self.last = Some(t);
        Ok(())
    }
}
