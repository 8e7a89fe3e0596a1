//! Reading recordings: the BROAD CSV layout and a generic CSV layout.
//!
//! Every recording is converted on reading to the units the estimator takes: accelerometer
//! in g, gyroscope in rad/s, both in the sensor frame after the optional axis mapping, and the
//! ground-truth "up" direction (a unit vector in the same frame) when the row has one.

use std::path::{Path, PathBuf};

use inclino_data::{finite_cell, TimeOrder};
pub use inclino_data::{is_broad_header, Error, BROAD_RATE_HZ, STANDARD_GRAVITY};

/// The embedded default recording: rows 7500..=10999 of BROAD trial 08 (see `data/README.md`).
pub const EMBEDDED_EXCERPT: &str = include_str!("../data/broad_08_excerpt.csv");

/// Name under which the embedded excerpt appears in tables.
pub const EMBEDDED_NAME: &str = "08_excerpt(embedded)";

/// One sample, converted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Time in seconds.
    pub t: f64,
    /// Specific force in g, sensor frame.
    pub acc: [f64; 3],
    /// Angular rate in rad/s, sensor frame, right-handed.
    pub gyr: [f64; 3],
    /// Ground-truth earth "up" in the sensor frame (unit vector), if the row has truth.
    pub up: Option<[f64; 3]>,
    /// Whether the row belongs to a motion phase (where BROAD scores errors).
    pub moving: bool,
}

/// A whole recording.
#[derive(Clone, Debug)]
pub struct Recording {
    /// Short name used in tables (the file stem).
    pub name: String,
    /// Where it came from (a path, or "embedded").
    pub source: String,
    /// Sample period in seconds.
    pub dt: f64,
    /// The samples.
    pub rows: Vec<Row>,
    /// Whether this recording enters the pooled "all" rows (false for the embedded excerpt
    /// when the full trial it was cut from is also studied).
    pub pooled: bool,
    /// The raw integer counts, when the file holds counts: each precision then converts them
    /// itself through `inclino::units` (as firmware would), not from the f64 values.
    pub raw: Option<RawCounts>,
}

/// Raw counts of a recording and how to convert them.
#[derive(Clone, Debug, PartialEq)]
pub struct RawCounts {
    /// Accelerometer counts per row and (counts per g, bits), if the accelerometer is in counts.
    pub acc: Option<(Vec<[i32; 3]>, f64, u8)>,
    /// Gyro counts per row and (counts per deg/s, bits), if the gyro is in counts.
    pub gyr: Option<(Vec<[i32; 3]>, f64, u8)>,
    /// Axis mapping applied after conversion.
    pub remap: AxisRemap,
}

impl Recording {
    /// Number of rows with ground truth.
    pub fn rows_with_truth(&self) -> usize {
        self.rows.iter().filter(|r| r.up.is_some()).count()
    }
    /// Number of rows with moving = 1 and ground truth.
    pub fn moving_rows_with_truth(&self) -> usize {
        self.rows
            .iter()
            .filter(|r| r.moving && r.up.is_some())
            .count()
    }
}

/// Unit of the accelerometer columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AccUnit {
    /// Already in g.
    G,
    /// m/s² (divided by [`STANDARD_GRAVITY`]).
    MetresPerSecondSquared,
    /// Signed raw counts (integers) of a `bits`-bit sensor, `per_g` counts per g, converted by
    /// `inclino::units`.
    Counts {
        /// Counts per g.
        per_g: f64,
        /// Width of the signed count in bits.
        bits: u8,
    },
}

/// Unit of the gyroscope columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GyrUnit {
    /// rad/s.
    RadPerSecond,
    /// deg/s.
    DegPerSecond,
    /// Signed raw counts (integers) of a `bits`-bit sensor, `per_dps` counts per deg/s,
    /// converted by `inclino::units`.
    Counts {
        /// Counts per deg/s.
        per_dps: f64,
        /// Width of the signed count in bits.
        bits: u8,
    },
}

/// Where the ground truth is (a recording without it cannot be studied).
#[derive(Clone, Debug, PartialEq)]
pub enum TruthColumns {
    /// An "up" vector in the sensor frame, three columns x, y, z (normalised on reading).
    Up([String; 3]),
    /// A sensor-to-earth quaternion, four columns w, x, y, z (earth z = up).
    Quaternion([String; 4]),
}

/// Axis mapping: output axis `i` is `sign[i] * input[index[i]]`, applied alike to the
/// accelerometer, the gyroscope and a ground-truth up vector. Written like `x,y,z` or `-y,x,z`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisRemap {
    /// Input axis feeding each output axis.
    pub index: [usize; 3],
    /// Sign applied to it.
    pub sign: [f64; 3],
}

impl AxisRemap {
    /// No change.
    pub const IDENTITY: AxisRemap = AxisRemap {
        index: [0, 1, 2],
        sign: [1.0, 1.0, 1.0],
    };

    /// Parses `x,y,z`, `-y,x,z` and the like. The mapping must be a permutation.
    pub fn parse(text: &str) -> Result<AxisRemap, String> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(format!(
                "axis map {text:?}: expected three comma-separated axes"
            ));
        }
        let mut index = [0usize; 3];
        let mut sign = [1.0; 3];
        for (i, p) in parts.iter().enumerate() {
            let (s, axis) = match p.strip_prefix('-') {
                Some(rest) => (-1.0, rest),
                None => (1.0, p.strip_prefix('+').unwrap_or(p)),
            };
            index[i] = match axis {
                "x" | "X" => 0,
                "y" | "Y" => 1,
                "z" | "Z" => 2,
                _ => return Err(format!("axis map {text:?}: unknown axis {p:?}")),
            };
            sign[i] = s;
        }
        let mut seen = [false; 3];
        for &k in &index {
            seen[k] = true;
        }
        if seen != [true; 3] {
            return Err(format!(
                "axis map {text:?}: each of x, y, z must appear once"
            ));
        }
        Ok(AxisRemap { index, sign })
    }

    /// Applies the mapping to a vector.
    pub fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        [
            self.sign[0] * v[self.index[0]],
            self.sign[1] * v[self.index[1]],
            self.sign[2] * v[self.index[2]],
        ]
    }
}

/// How to read a generic CSV file (BROAD files are read by `inclino_data`).
#[derive(Clone, Debug, PartialEq)]
pub struct InputSpec {
    /// Time column (seconds).
    pub time: String,
    /// Accelerometer columns x, y, z.
    pub acc: [String; 3],
    /// Gyroscope columns x, y, z.
    pub gyr: [String; 3],
    /// Ground truth.
    pub truth: TruthColumns,
    /// Column holding 1 for motion phases (all rows count as moving if absent).
    pub moving: Option<String>,
    /// Accelerometer unit.
    pub acc_unit: AccUnit,
    /// Gyroscope unit.
    pub gyr_unit: GyrUnit,
    /// Axis mapping.
    pub remap: AxisRemap,
    /// Sample rate in Hz; if absent, taken from the median time step.
    pub rate_hz: Option<f64>,
}

/// How to read a file.
#[derive(Clone, Debug, PartialEq)]
pub enum Format {
    /// BROAD's layout (`inclino_data::read_broad`): m/s², rad/s, `gt_up_*`, `moving`,
    /// [`BROAD_RATE_HZ`].
    Broad,
    /// Another CSV layout, described by the column and unit flags.
    Generic(Box<InputSpec>),
}

/// Per-axis reading of a sensor's three cells into physical units.
enum Reader {
    /// A float cell times a scale.
    Scale(f64),
    /// A float cell divided by a number of units (m/s² by standard gravity, as every reader of
    /// BROAD does).
    Per(f64),
    /// Integer counts through the library's converter.
    Counts(inclino::units::Converter<f64>),
}

impl Reader {
    fn acc(unit: AccUnit) -> Result<Reader, String> {
        Ok(match unit {
            AccUnit::G => Reader::Scale(1.0),
            AccUnit::MetresPerSecondSquared => Reader::Per(STANDARD_GRAVITY),
            AccUnit::Counts { per_g, bits } => {
                Reader::Counts(crate::units::channel::<f64>(bits, per_g, false)?)
            }
        })
    }
    fn gyr(unit: GyrUnit) -> Result<Reader, String> {
        Ok(match unit {
            GyrUnit::RadPerSecond => Reader::Scale(1.0),
            GyrUnit::DegPerSecond => Reader::Scale(std::f64::consts::PI / 180.0),
            GyrUnit::Counts { per_dps, bits } => {
                Reader::Counts(crate::units::channel::<f64>(bits, per_dps, true)?)
            }
        })
    }
    /// The value of a cell (an empty, NaN or infinite cell is an error) and, for counts, the
    /// count.
    fn read(&self, cell: &str, column: &str) -> Result<(f64, Option<i32>), String> {
        match self {
            Reader::Scale(k) => finite_cell(cell, column).map(|v| (v * k, None)),
            Reader::Per(k) => finite_cell(cell, column).map(|v| (v / k, None)),
            Reader::Counts(c) => crate::units::convert_cell(c, cell)
                .map(|(v, n)| (v, Some(n)))
                .map_err(|m| format!("column {column:?}: {m}")),
        }
    }
}

/// Earth "up" in the sensor frame from a sensor-to-earth quaternion (w first):
/// `[2(xz − wy), 2(yz + wx), w² − x² − y² + z²]`, normalised (as in the data README).
pub fn up_from_quaternion(w: f64, x: f64, y: f64, z: f64) -> [f64; 3] {
    let n2 = w * w + x * x + y * y + z * z;
    [
        2.0 * (x * z - w * y) / n2,
        2.0 * (y * z + w * x) / n2,
        (w * w - x * x - y * y + z * z) / n2,
    ]
}

fn normalize(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 0.0 && n.is_finite() {
        Some(v.map(|c| c / n))
    } else {
        None
    }
}

/// A unit truth vector, or an error if it has no direction.
fn unit_truth(v: [f64; 3]) -> Result<[f64; 3], String> {
    normalize(v).ok_or_else(|| "ground truth has zero or non-finite length".to_string())
}

/// The recording's name: the file stem.
fn stem(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_owned())
}

/// The checks every recording must pass before it is studied: at least two rows, and ground
/// truth on some rows in motion (the error is measured there).
fn checked(r: Recording) -> Result<Recording, Error> {
    if r.rows.len() < 2 {
        return Err(Error::new(
            &r.source,
            None,
            format!("only {} data rows", r.rows.len()),
        ));
    }
    if r.rows_with_truth() == 0 {
        return Err(Error::new(
            &r.source,
            None,
            "no row has ground truth: nothing to measure the estimate against",
        ));
    }
    if r.moving_rows_with_truth() == 0 {
        return Err(Error::new(
            &r.source,
            None,
            "no row in motion (moving = 1) has ground truth: the error is measured there",
        ));
    }
    Ok(r)
}

/// Parses BROAD text through `inclino_data` and converts it: acc to g, `gt_up` normalised.
pub fn parse_broad(text: &str, file: &str) -> Result<Recording, Error> {
    let raw = inclino_data::parse_broad(text, file)?;
    let mut rows = Vec::with_capacity(raw.len());
    for (i, b) in raw.iter().enumerate() {
        let up = match b.gt_up {
            Some(u) => Some(unit_truth(u).map_err(|m| Error::new(file, Some(i as u64 + 2), m))?),
            None => None,
        };
        rows.push(Row {
            t: b.t_s,
            acc: b.acc_g(),
            gyr: b.gyr_rad_s,
            up,
            moving: b.moving,
        });
    }
    checked(Recording {
        name: stem(file),
        source: file.to_owned(),
        dt: 1.0 / BROAD_RATE_HZ,
        rows,
        pooled: true,
        raw: None,
    })
}

/// Parses CSV text in `format`. `file` names the source in error messages (`FILE:LINE: what`).
pub fn parse_csv(text: &str, file: &str, format: &Format) -> Result<Recording, Error> {
    match format {
        Format::Broad => parse_broad(text, file),
        Format::Generic(spec) => parse_generic(text, file, spec),
    }
}

fn parse_generic(text: &str, file: &str, spec: &InputSpec) -> Result<Recording, Error> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let cols = rdr
        .headers()
        .map_err(|e| Error::from_csv(file, &e))?
        .clone();
    if cols.is_empty() {
        return Err(Error::new(file, None, "empty file (no header line)"));
    }
    let find = |name: &str| -> Result<usize, Error> {
        cols.iter().position(|c| c == name).ok_or_else(|| {
            Error::new(
                file,
                Some(1),
                format!(
                    "header has no column {name:?} (columns: {})",
                    cols.iter().collect::<Vec<_>>().join(",")
                ),
            )
        })
    };
    let find3 = |names: &[String; 3]| -> Result<[usize; 3], Error> {
        Ok([find(&names[0])?, find(&names[1])?, find(&names[2])?])
    };
    let i_t = find(&spec.time)?;
    let i_acc = find3(&spec.acc)?;
    let i_gyr = find3(&spec.gyr)?;
    let i_truth: Vec<usize> = match &spec.truth {
        TruthColumns::Up(c) => c.iter().map(|n| find(n)).collect::<Result<_, _>>()?,
        TruthColumns::Quaternion(c) => c.iter().map(|n| find(n)).collect::<Result<_, _>>()?,
    };
    let i_moving = spec.moving.as_deref().map(find).transpose()?;

    let acc_reader = Reader::acc(spec.acc_unit).map_err(|m| Error::new(file, None, m))?;
    let gyr_reader = Reader::gyr(spec.gyr_unit).map_err(|m| Error::new(file, None, m))?;
    let mut rows = Vec::new();
    let mut acc_counts: Vec<[i32; 3]> = Vec::new();
    let mut gyr_counts: Vec<[i32; 3]> = Vec::new();
    let mut order = TimeOrder::default();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| Error::from_csv(file, &e))?;
        let line = rec.position().map(csv::Position::line);
        let at = |m: String| Error::new(file, line, m);
        let cell = |k: usize| rec.get(k).unwrap_or("");
        let t = finite_cell(cell(i_t), &cols[i_t]).map_err(at)?;
        order.push(t).map_err(at)?;
        let sensor =
            |reader: &Reader, idx: [usize; 3]| -> Result<([f64; 3], Option<[i32; 3]>), Error> {
                let mut v = [0.0; 3];
                let mut n = [0i32; 3];
                let mut counted = true;
                for (j, &k) in idx.iter().enumerate() {
                    let (x, c) = reader.read(cell(k), &cols[k]).map_err(at)?;
                    v[j] = x;
                    match c {
                        Some(c) => n[j] = c,
                        None => counted = false,
                    }
                }
                Ok((v, counted.then_some(n)))
            };
        let (acc, acc_n) = sensor(&acc_reader, i_acc)?;
        let (gyr, gyr_n) = sensor(&gyr_reader, i_gyr)?;
        acc_counts.extend(acc_n);
        gyr_counts.extend(gyr_n);
        // Ground truth: all cells empty = no truth on this row; some empty = malformed.
        let empty = i_truth.iter().filter(|&&k| cell(k).is_empty()).count();
        let up = if empty == i_truth.len() {
            None
        } else if empty > 0 {
            return Err(at(
                "ground truth is partly empty (all its cells must be filled, or all empty)".into(),
            ));
        } else {
            let v: Vec<f64> = i_truth
                .iter()
                .map(|&k| finite_cell(cell(k), &cols[k]))
                .collect::<Result<_, _>>()
                .map_err(at)?;
            let raw = match spec.truth {
                TruthColumns::Quaternion(_) => up_from_quaternion(v[0], v[1], v[2], v[3]),
                TruthColumns::Up(_) => [v[0], v[1], v[2]],
            };
            Some(spec.remap.apply(unit_truth(raw).map_err(at)?))
        };
        let moving = match i_moving {
            None => true,
            Some(k) => match cell(k) {
                "1" | "1.0" | "true" => true,
                "0" | "0.0" | "false" => false,
                other => {
                    return Err(at(format!(
                        "column {:?}: {other:?} is not 0 or 1",
                        &cols[k]
                    )))
                }
            },
        };
        rows.push(Row {
            t,
            acc: spec.remap.apply(acc),
            gyr: spec.remap.apply(gyr),
            up,
            moving,
        });
    }
    let dt = match spec.rate_hz {
        Some(r) if r > 0.0 && r.is_finite() => 1.0 / r,
        Some(r) => {
            return Err(Error::new(
                file,
                None,
                format!("sample rate {r} Hz is not positive"),
            ))
        }
        None => {
            // Time strictly increases (checked above), so the median step is positive.
            let mut d: Vec<f64> = rows.windows(2).map(|w| w[1].t - w[0].t).collect();
            d.sort_by(f64::total_cmp);
            d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
        }
    };
    checked(Recording {
        name: stem(file),
        source: file.to_owned(),
        dt,
        rows,
        pooled: true,
        raw: match (spec.acc_unit, spec.gyr_unit) {
            (AccUnit::Counts { .. }, _) | (_, GyrUnit::Counts { .. }) => Some(RawCounts {
                acc: match spec.acc_unit {
                    AccUnit::Counts { per_g, bits } => Some((acc_counts, per_g, bits)),
                    _ => None,
                },
                gyr: match spec.gyr_unit {
                    GyrUnit::Counts { per_dps, bits } => Some((gyr_counts, per_dps, bits)),
                    _ => None,
                },
                remap: spec.remap,
            }),
            _ => None,
        },
    })
}

/// Reads a file; `format = None` means: BROAD if the header is BROAD's, otherwise an error
/// asking for the column flags.
pub fn read_file(path: &Path, format: Option<&Format>) -> Result<Recording, Error> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::new(&file, None, format!("cannot read: {e}")))?;
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    match format {
        Some(f) => parse_csv(&text, &file, f),
        None if is_broad_header(first) => parse_broad(&text, &file),
        None => Err(Error::new(
            &file,
            Some(1),
            "not the BROAD layout: give the generic-CSV flags (--time-col, --acc-cols, \
             --gyr-cols, --up-cols or --quat-cols, ...)",
        )),
    }
}

/// The embedded excerpt, parsed.
pub fn embedded() -> Result<Recording, Error> {
    let mut r = parse_broad(EMBEDDED_EXCERPT, "embedded")?;
    r.name = EMBEDDED_NAME.into();
    r.source =
        "embedded: inclino-study/data/broad_08_excerpt.csv (BROAD trial 08, rows 7500-10999)"
            .into();
    Ok(r)
}

/// The CSV files of a directory (sorted by name), or the path itself if it is a file.
pub fn expand_path(path: &Path) -> Result<Vec<PathBuf>, Error> {
    let shown = path.display().to_string();
    if path.is_dir() {
        let rd = std::fs::read_dir(path)
            .map_err(|e| Error::new(&shown, None, format!("cannot list directory: {e}")))?;
        let mut v: Vec<PathBuf> = rd
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv")))
            .collect();
        v.sort();
        Ok(v)
    } else if path.is_file() {
        Ok(vec![path.to_path_buf()])
    } else {
        Err(Error::new(&shown, None, "no such file or directory"))
    }
}
