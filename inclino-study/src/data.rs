//! Reading recordings: the BROAD CSV layout and a generic CSV layout.
//!
//! Every recording is converted on reading to the units the estimator takes: accelerometer
//! in g, gyroscope in rad/s, both in the sensor frame after the optional axis mapping, and the
//! ground-truth "up" direction (a unit vector in the same frame) when the row has one.

use std::fmt;
use std::path::{Path, PathBuf};

/// Standard gravity in m/s² (the conversion BROAD's m/s² readings go through to reach g).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// BROAD's sample rate in Hz (the dataset's `t_s` is sample index / this rate).
pub const BROAD_RATE_HZ: f64 = 285.714;

/// The embedded default recording: rows 7500..=10999 of BROAD trial 08 (see `data/README.md`).
pub const EMBEDDED_EXCERPT: &str = include_str!("../data/broad_08_excerpt.csv");

/// Name under which the embedded excerpt appears in tables.
pub const EMBEDDED_NAME: &str = "08_excerpt(embedded)";

/// The columns of a BROAD CSV file, in order.
pub const BROAD_HEADER: [&str; 15] = [
    "t_s", "acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z", "gt_qw", "gt_qx", "gt_qy",
    "gt_qz", "gt_up_x", "gt_up_y", "gt_up_z", "moving",
];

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

/// An input error, naming the file and, where it applies, the line (1-based, header = 1).
#[derive(Clone, Debug, PartialEq)]
pub struct DataError {
    /// The file (or "embedded").
    pub file: String,
    /// The 1-based line number, if the error concerns a line.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for DataError {}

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

/// Where the ground truth is, if anywhere.
#[derive(Clone, Debug, PartialEq)]
pub enum TruthColumns {
    /// No ground truth.
    None,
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

/// How to read a generic CSV file. `InputSpec::broad()` is the BROAD layout.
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

fn names<const N: usize>(list: [&str; N]) -> [String; N] {
    list.map(str::to_owned)
}

impl InputSpec {
    /// The BROAD layout (see the dataset's README): m/s², rad/s, `gt_up_*`, `moving`, 285.714 Hz.
    pub fn broad() -> InputSpec {
        InputSpec {
            time: "t_s".into(),
            acc: names(["acc_x", "acc_y", "acc_z"]),
            gyr: names(["gyr_x", "gyr_y", "gyr_z"]),
            truth: TruthColumns::Up(names(["gt_up_x", "gt_up_y", "gt_up_z"])),
            moving: Some("moving".into()),
            acc_unit: AccUnit::MetresPerSecondSquared,
            gyr_unit: GyrUnit::RadPerSecond,
            remap: AxisRemap::IDENTITY,
            rate_hz: Some(BROAD_RATE_HZ),
        }
    }
}

/// Whether a header line is the BROAD layout.
pub fn is_broad_header(header: &str) -> bool {
    let cols: Vec<&str> = header.trim().split(',').map(str::trim).collect();
    cols == BROAD_HEADER
}

/// Per-axis reading of a sensor's three cells into physical units.
enum Reader {
    /// A float cell times a scale.
    Scale(f64),
    /// Integer counts through the library's converter.
    Counts(inclino::units::Converter<f64>),
}

impl Reader {
    fn acc(unit: AccUnit) -> Result<Reader, String> {
        Ok(match unit {
            AccUnit::G => Reader::Scale(1.0),
            AccUnit::MetresPerSecondSquared => Reader::Scale(1.0 / STANDARD_GRAVITY),
            AccUnit::Counts { per_g, bits } => {
                Reader::Counts(crate::units::channel(bits, per_g, false)?)
            }
        })
    }
    fn gyr(unit: GyrUnit) -> Result<Reader, String> {
        Ok(match unit {
            GyrUnit::RadPerSecond => Reader::Scale(1.0),
            GyrUnit::DegPerSecond => Reader::Scale(std::f64::consts::PI / 180.0),
            GyrUnit::Counts { per_dps, bits } => {
                Reader::Counts(crate::units::channel(bits, per_dps, true)?)
            }
        })
    }
    fn read(&self, cell: &str) -> Result<f64, String> {
        match self {
            Reader::Scale(k) => cell
                .parse::<f64>()
                .map(|v| if *k == 1.0 { v } else { v * k })
                .map_err(|_| format!("{cell:?} is not a number")),
            Reader::Counts(c) => crate::units::convert_cell(c, cell).map(|(v, _)| v),
        }
    }
    fn count(&self, cell: &str) -> Option<i32> {
        match self {
            Reader::Scale(_) => None,
            Reader::Counts(_) => crate::units::parse_count(cell),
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

/// Parses CSV text. `file` names the source in error messages.
pub fn parse_csv(text: &str, file: &str, spec: &InputSpec) -> Result<Recording, DataError> {
    let err = |line: Option<usize>, message: String| DataError {
        file: file.to_owned(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let header = loop {
        match lines.next() {
            Some((_, l)) if l.trim().is_empty() => continue,
            Some((i, l)) => break (i + 1, l),
            None => return Err(err(None, "empty file (no header line)".into())),
        }
    };
    let cols: Vec<&str> = header.1.trim().split(',').map(str::trim).collect();
    let find = |name: &str| -> Result<usize, DataError> {
        cols.iter().position(|c| *c == name).ok_or_else(|| {
            err(
                Some(header.0),
                format!(
                    "header has no column {name:?} (columns: {})",
                    cols.join(",")
                ),
            )
        })
    };
    let i_t = find(&spec.time)?;
    let i_acc = [
        find(&spec.acc[0])?,
        find(&spec.acc[1])?,
        find(&spec.acc[2])?,
    ];
    let i_gyr = [
        find(&spec.gyr[0])?,
        find(&spec.gyr[1])?,
        find(&spec.gyr[2])?,
    ];
    let i_truth: Vec<usize> = match &spec.truth {
        TruthColumns::None => vec![],
        TruthColumns::Up(c) => c.iter().map(|n| find(n)).collect::<Result<_, _>>()?,
        TruthColumns::Quaternion(c) => c.iter().map(|n| find(n)).collect::<Result<_, _>>()?,
    };
    let i_moving = match &spec.moving {
        Some(n) => Some(find(n)?),
        None => None,
    };

    let acc_reader = Reader::acc(spec.acc_unit).map_err(|m| err(None, m))?;
    let gyr_reader = Reader::gyr(spec.gyr_unit).map_err(|m| err(None, m))?;
    let mut rows = Vec::new();
    let mut acc_counts: Vec<[i32; 3]> = Vec::new();
    let mut gyr_counts: Vec<[i32; 3]> = Vec::new();
    let mut cells: Vec<&str> = Vec::with_capacity(cols.len());
    for (i, line) in lines {
        let lineno = i + 1;
        if line.trim().is_empty() {
            continue;
        }
        cells.clear();
        cells.extend(line.split(',').map(str::trim));
        if cells.len() != cols.len() {
            return Err(err(
                Some(lineno),
                format!("expected {} cells, found {}", cols.len(), cells.len()),
            ));
        }
        let num = |k: usize| -> Result<f64, DataError> {
            let c = cells[k];
            c.parse::<f64>().map_err(|_| {
                err(
                    Some(lineno),
                    format!("column {:?}: {c:?} is not a number", cols[k]),
                )
            })
        };
        let sensor = |reader: &Reader, k: usize| -> Result<f64, DataError> {
            reader
                .read(cells[k])
                .map_err(|m| err(Some(lineno), format!("column {:?}: {m}", cols[k])))
        };
        let t = num(i_t)?;
        let acc = [
            sensor(&acc_reader, i_acc[0])?,
            sensor(&acc_reader, i_acc[1])?,
            sensor(&acc_reader, i_acc[2])?,
        ];
        let gyr = [
            sensor(&gyr_reader, i_gyr[0])?,
            sensor(&gyr_reader, i_gyr[1])?,
            sensor(&gyr_reader, i_gyr[2])?,
        ];
        // Ground truth: all cells empty = no truth on this row; some empty = malformed.
        let up = if i_truth.is_empty() {
            None
        } else {
            let empty = i_truth.iter().filter(|&&k| cells[k].is_empty()).count();
            if empty == i_truth.len() {
                None
            } else if empty > 0 {
                return Err(err(
                    Some(lineno),
                    "ground truth is partly empty (all its cells must be filled, or all empty)"
                        .into(),
                ));
            } else {
                let v: Vec<f64> = i_truth.iter().map(|&k| num(k)).collect::<Result<_, _>>()?;
                let raw = match spec.truth {
                    TruthColumns::Quaternion(_) => up_from_quaternion(v[0], v[1], v[2], v[3]),
                    _ => [v[0], v[1], v[2]],
                };
                match normalize(raw) {
                    Some(u) => Some(spec.remap.apply(u)),
                    None => {
                        return Err(err(
                            Some(lineno),
                            "ground truth has zero or non-finite length".into(),
                        ))
                    }
                }
            }
        };
        let moving = match i_moving {
            None => true,
            Some(k) => match cells[k] {
                "1" | "1.0" | "true" => true,
                "0" | "0.0" | "false" => false,
                other => {
                    return Err(err(
                        Some(lineno),
                        format!("column {:?}: {other:?} is not 0 or 1", cols[k]),
                    ))
                }
            },
        };
        if let [Some(x), Some(y), Some(z)] = i_acc.map(|k| acc_reader.count(cells[k])) {
            acc_counts.push([x, y, z]);
        }
        if let [Some(x), Some(y), Some(z)] = i_gyr.map(|k| gyr_reader.count(cells[k])) {
            gyr_counts.push([x, y, z]);
        }
        rows.push(Row {
            t,
            acc: spec.remap.apply(acc),
            gyr: spec.remap.apply(gyr),
            up,
            moving,
        });
    }
    if rows.len() < 2 {
        return Err(err(None, format!("only {} data rows", rows.len())));
    }
    let dt = match spec.rate_hz {
        Some(r) if r > 0.0 && r.is_finite() => 1.0 / r,
        Some(r) => return Err(err(None, format!("sample rate {r} Hz is not positive"))),
        None => {
            let mut d: Vec<f64> = rows.windows(2).map(|w| w[1].t - w[0].t).collect();
            d.sort_by(f64::total_cmp);
            let median = d[d.len() / 2];
            if !(median > 0.0 && median.is_finite()) {
                return Err(err(
                    None,
                    format!("median time step {median} s is not positive: give --rate"),
                ));
            }
            median
        }
    };
    let name = Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_owned());
    Ok(Recording {
        name,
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

/// Reads a file; `spec = None` means: BROAD layout if the header is BROAD's, otherwise an error
/// asking for the column flags.
pub fn read_file(path: &Path, spec: Option<&InputSpec>) -> Result<Recording, DataError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| DataError {
        file: file.clone(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    let first = text.lines().find(|l| !l.trim().is_empty()).unwrap_or("");
    match spec {
        Some(s) => parse_csv(&text, &file, s),
        None if is_broad_header(first) => parse_csv(&text, &file, &InputSpec::broad()),
        None => Err(DataError {
            file,
            line: Some(1),
            message: "not the BROAD layout: give the generic-CSV flags (--time-col, --acc-cols, \
                      --gyr-cols, ...)"
                .into(),
        }),
    }
}

/// The embedded excerpt, parsed.
pub fn embedded() -> Result<Recording, DataError> {
    let mut r = parse_csv(EMBEDDED_EXCERPT, "embedded", &InputSpec::broad())?;
    r.name = EMBEDDED_NAME.into();
    r.source =
        "embedded: inclino-study/data/broad_08_excerpt.csv (BROAD trial 08, rows 7500-10999)"
            .into();
    Ok(r)
}

/// The CSV files of a directory (sorted by name), or the path itself if it is a file.
pub fn expand_path(path: &Path) -> Result<Vec<PathBuf>, DataError> {
    if path.is_dir() {
        let rd = std::fs::read_dir(path).map_err(|e| DataError {
            file: path.display().to_string(),
            line: None,
            message: format!("cannot list directory: {e}"),
        })?;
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
        Err(DataError {
            file: path.display().to_string(),
            line: None,
            message: "no such file or directory".into(),
        })
    }
}
