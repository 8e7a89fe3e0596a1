//! BROAD's CSV layout (see the shared data's README): reading and checking it.

use std::io::Read;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::{Error, TimeOrder, BROAD_HEADER, BROAD_TRIALS, STANDARD_GRAVITY};

/// One row of a BROAD CSV file, in the dataset's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BroadRow {
    /// Time in s (sample index / [`crate::BROAD_RATE_HZ`]).
    pub t_s: f64,
    /// Specific force in m/s², sensor frame (about +9.8 on the axis pointing up).
    pub acc_ms2: [f64; 3],
    /// Angular rate in rad/s, sensor frame, right-handed, raw (with its rest bias).
    pub gyr_rad_s: [f64; 3],
    /// Ground-truth orientation, sensor-to-earth (ENU), w first; `None` where the markers
    /// were hidden.
    pub gt_quat: Option<[f64; 4]>,
    /// Earth "up" in the sensor frame, from that quaternion; `None` where the markers were
    /// hidden.
    pub gt_up: Option<[f64; 3]>,
    /// Whether the row belongs to a motion phase (where BROAD scores errors).
    pub moving: bool,
}

impl BroadRow {
    /// The accelerometer in g ([`BroadRow::acc_ms2`] / [`STANDARD_GRAVITY`]).
    pub fn acc_g(&self) -> [f64; 3] {
        self.acc_ms2.map(|a| a / STANDARD_GRAVITY)
    }
}

/// The sensor cells of a row, found by header name; every cell may be empty, and what must
/// not be is checked after.
#[derive(Deserialize)]
struct RawSensors {
    t_s: Option<f64>,
    acc_x: Option<f64>,
    acc_y: Option<f64>,
    acc_z: Option<f64>,
    gyr_x: Option<f64>,
    gyr_y: Option<f64>,
    gyr_z: Option<f64>,
}

/// The ground-truth and phase cells of a BROAD row, found by header name.
#[derive(Deserialize)]
struct RawTruth {
    gt_qw: Option<f64>,
    gt_qx: Option<f64>,
    gt_qy: Option<f64>,
    gt_qz: Option<f64>,
    gt_up_x: Option<f64>,
    gt_up_y: Option<f64>,
    gt_up_z: Option<f64>,
    moving: Option<f64>,
}

/// A cell that must hold a finite number.
fn required(v: Option<f64>, column: &str) -> Result<f64, String> {
    match v {
        None => Err(format!("column {column:?}: empty cell")),
        Some(x) if !x.is_finite() => Err(format!("column {column:?}: {x} is not a finite number")),
        Some(x) => Ok(x),
    }
}

/// A group of cells that are all filled (finite) or all empty.
fn group<const N: usize>(cells: [Option<f64>; N], what: &str) -> Result<Option<[f64; N]>, String> {
    if cells.iter().all(Option::is_none) {
        return Ok(None);
    }
    let mut out = [0.0; N];
    for (o, c) in out.iter_mut().zip(cells) {
        match c {
            Some(x) if x.is_finite() => *o = x,
            Some(x) => return Err(format!("{what}: {x} is not a finite number")),
            None => {
                return Err(format!(
                    "{what} is partly empty (all its cells must be filled, or all empty)"
                ))
            }
        }
    }
    Ok(Some(out))
}

impl RawSensors {
    fn check(self) -> Result<SensorRow, String> {
        Ok(SensorRow {
            t_s: required(self.t_s, "t_s")?,
            acc_ms2: [
                required(self.acc_x, "acc_x")?,
                required(self.acc_y, "acc_y")?,
                required(self.acc_z, "acc_z")?,
            ],
            gyr_rad_s: [
                required(self.gyr_x, "gyr_x")?,
                required(self.gyr_y, "gyr_y")?,
                required(self.gyr_z, "gyr_z")?,
            ],
        })
    }
}

impl RawTruth {
    fn check(self, s: SensorRow) -> Result<BroadRow, String> {
        let moving = match self.moving {
            Some(1.0) => true,
            Some(0.0) => false,
            Some(m) => return Err(format!("column \"moving\": {m} is not 0 or 1")),
            None => return Err("column \"moving\": empty cell".into()),
        };
        Ok(BroadRow {
            t_s: s.t_s,
            acc_ms2: s.acc_ms2,
            gyr_rad_s: s.gyr_rad_s,
            gt_quat: group(
                [self.gt_qw, self.gt_qx, self.gt_qy, self.gt_qz],
                "ground-truth quaternion (gt_q*)",
            )?,
            gt_up: group(
                [self.gt_up_x, self.gt_up_y, self.gt_up_z],
                "ground-truth up (gt_up_*)",
            )?,
            moving,
        })
    }
}

/// Reads CSV rows: checks the header with `header_ok`, then hands every record's sensor cells
/// (checked: finite, time strictly increasing) with the record to `each`. Errors name the file
/// and line.
fn read_rows<R: Read>(
    reader: R,
    file: &str,
    header_ok: impl Fn(&csv::StringRecord) -> Result<(), String>,
    mut each: impl FnMut(SensorRow, &csv::StringRecord, &csv::StringRecord) -> Result<(), String>,
) -> Result<(), Error> {
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header = r.headers().map_err(|e| Error::from_csv(file, &e))?.clone();
    header_ok(&header).map_err(|m| Error::new(file, Some(1), m))?;
    let mut order = TimeOrder::default();
    let mut rec = csv::StringRecord::new();
    loop {
        match r.read_record(&mut rec) {
            Ok(true) => {}
            Ok(false) => return Ok(()),
            Err(e) => return Err(Error::from_csv(file, &e)),
        }
        let line = rec.position().map(csv::Position::line);
        let at = |m: String| Error::new(file, line, m);
        let sensors = deserialize::<RawSensors>(&rec, &header)
            .and_then(RawSensors::check)
            .map_err(at)?;
        order.push(sensors.t_s).map_err(at)?;
        each(sensors, &rec, &header).map_err(at)?;
    }
}

/// Deserialises the columns of `T` from a record by header name; a cell that is not a number
/// is reported with its column.
fn deserialize<T: serde::de::DeserializeOwned>(
    rec: &csv::StringRecord,
    header: &csv::StringRecord,
) -> Result<T, String> {
    rec.deserialize(Some(header)).map_err(|e| match e.kind() {
        csv::ErrorKind::Deserialize { err, .. } => {
            match err.field().and_then(|k| header.get(k as usize)) {
                Some(col) => format!("column {col:?}: {}", err.kind()),
                None => err.to_string(),
            }
        }
        _ => e.to_string(),
    })
}

/// The sensor part of a BROAD row: what an excerpt without ground truth holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorRow {
    /// Time in s.
    pub t_s: f64,
    /// Specific force in m/s², sensor frame.
    pub acc_ms2: [f64; 3],
    /// Angular rate in rad/s, sensor frame, right-handed.
    pub gyr_rad_s: [f64; 3],
}

impl SensorRow {
    /// The accelerometer in g ([`SensorRow::acc_ms2`] / [`STANDARD_GRAVITY`]).
    pub fn acc_g(&self) -> [f64; 3] {
        self.acc_ms2.map(|a| a / STANDARD_GRAVITY)
    }
}

/// Reads the sensor columns (`t_s`, `acc_x..z`, `gyr_x..z`, found by name: any other columns,
/// such as BROAD's ground truth, are ignored) of a CSV file in BROAD's units, with the same
/// checks as [`read_broad_from`]: every such cell a finite number, time strictly increasing.
pub fn read_sensors_from<R: Read>(reader: R, file: &str) -> Result<Vec<SensorRow>, Error> {
    let mut rows = Vec::new();
    let header_ok = |h: &csv::StringRecord| match BROAD_HEADER[..7]
        .iter()
        .find(|name| !h.iter().any(|c| c == **name))
    {
        Some(name) => Err(format!("header has no column {name:?}")),
        None => Ok(()),
    };
    read_rows(reader, file, header_ok, |sensors, _, _| {
        rows.push(sensors);
        Ok(())
    })?;
    Ok(rows)
}

/// [`read_sensors_from`] on a file; errors name it as `path` shows.
pub fn read_sensors(path: &Path) -> Result<Vec<SensorRow>, Error> {
    let file = path.display().to_string();
    let f = std::fs::File::open(path)
        .map_err(|e| Error::new(&file, None, format!("cannot read: {e}")))?;
    read_sensors_from(std::io::BufReader::new(f), &file)
}

/// Whether a header line is BROAD's layout.
pub fn is_broad_header(header: &str) -> bool {
    header
        .trim()
        .split(',')
        .map(str::trim)
        .eq(BROAD_HEADER.iter().copied())
}

/// Reads BROAD CSV from `reader`; `file` names it in errors. Checks that the header is BROAD's,
/// that every row has its 15 cells, that time and the sensor cells are finite numbers, that time
/// strictly increases, that each ground-truth group is filled or empty as a whole, and that
/// `moving` is 0 or 1. The first problem is returned as `FILE:LINE: what`.
pub fn read_broad_from<R: Read>(reader: R, file: &str) -> Result<Vec<BroadRow>, Error> {
    let mut rows = Vec::new();
    let header_ok = |h: &csv::StringRecord| {
        if h.iter().eq(BROAD_HEADER.iter().copied()) {
            Ok(())
        } else {
            Err(format!(
                "not BROAD's header: expected {:?}, found {:?}",
                BROAD_HEADER.join(","),
                h.iter().collect::<Vec<_>>().join(",")
            ))
        }
    };
    read_rows(reader, file, header_ok, |sensors, rec, header| {
        let truth = deserialize::<RawTruth>(rec, header)?;
        rows.push(truth.check(sensors)?);
        Ok(())
    })?;
    Ok(rows)
}

/// [`read_broad_from`] on text (an embedded excerpt, say).
pub fn parse_broad(text: &str, file: &str) -> Result<Vec<BroadRow>, Error> {
    read_broad_from(text.as_bytes(), file)
}

/// [`read_broad_from`] on a file; errors name it as `path` shows.
pub fn read_broad(path: &Path) -> Result<Vec<BroadRow>, Error> {
    let file = path.display().to_string();
    let f = std::fs::File::open(path)
        .map_err(|e| Error::new(&file, None, format!("cannot read: {e}")))?;
    read_broad_from(std::io::BufReader::new(f), &file)
}

/// Where the shared BROAD trials are: the directory named by the environment variable
/// `INCLINO_BROAD_DIR` if set, else `shared/data/broad` beside the workspace, else
/// `../shared/data/broad` from the current directory (canonicalised); `None` if none of them is
/// a directory.
pub fn find_broad_dir() -> Option<PathBuf> {
    let candidates = [
        std::env::var_os("INCLINO_BROAD_DIR").map(PathBuf::from),
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/broad")),
        std::env::current_dir()
            .ok()
            .map(|d| d.join("../shared/data/broad")),
    ];
    let dir = candidates.into_iter().flatten().find(|p| p.is_dir())?;
    Some(std::fs::canonicalize(&dir).unwrap_or(dir))
}

/// The paths of the five shared trials ([`BROAD_TRIALS`]) in `dir`; an error names the first
/// one missing.
pub fn shared_trials(dir: &Path) -> Result<[PathBuf; 5], Error> {
    let paths = BROAD_TRIALS.map(|n| dir.join(n));
    match paths.iter().find(|p| !p.is_file()) {
        Some(p) => Err(Error::new(
            &p.display().to_string(),
            None,
            "shared BROAD trial not found",
        )),
        None => Ok(paths),
    }
}
