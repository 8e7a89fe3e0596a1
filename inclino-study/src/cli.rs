//! The command line (clap derive).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use clap::{Args as ClapArgs, Parser, ValueEnum};

use crate::configs::{self, Precision};
use crate::data::{self, AccUnit, AxisRemap, Format, GyrUnit, InputSpec, Recording, TruthColumns};
use crate::model::{self, HostTiming, Outcome};
use crate::{cost, report, study};

const ABOUT: &str = "Accuracy study of inclino on real IMU recordings: inclination error \
against ground truth and deviation from f64, for every precision (f64, f32, I4F28, I8F24, \
I16F16, I4F12, I6F10), form (SinTan, CotSec) and option, beside Madgwick, Mahony, \
accelerometer-only and gyro-only peers; and which precision and mode to pick on which chip.";

fn after_help() -> String {
    format!(
        "Inputs: the embedded excerpt of BROAD trial 08 always (unless --no-embedded); plus, \
         when no --data is given, the BROAD trials in ../shared/data/broad beside the repository \
         (or in INCLINO_BROAD_DIR) if that directory exists. Files whose header is BROAD's are \
         read as BROAD (m/s², rad/s, gt_up, moving, {} Hz); other files as generic CSV with the \
         column and unit flags. Bad input (a malformed, NaN or empty sensor cell, time that \
         repeats or goes backwards, a recording without ground truth) stops the run with \
         FILE:LINE and exit status 2, before anything is written.",
        inclino_data::BROAD_RATE_HZ
    )
}

/// How to read `--data` files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// BROAD if the header is BROAD's, else generic.
    Auto,
    /// BROAD's layout.
    Broad,
    /// Generic CSV, by the column and unit flags.
    Generic,
}

/// The flags.
#[derive(Debug, Parser)]
#[command(name = "inclino-study", version, about = ABOUT, after_help = after_help())]
pub struct Args {
    /// A recording, or a directory of .csv recordings (repeatable)
    #[arg(long, value_name = "FILE_OR_DIR")]
    pub data: Vec<PathBuf>,
    /// Do not study the embedded BROAD excerpt
    #[arg(long)]
    pub no_embedded: bool,
    /// Do not look for ../shared/data/broad when no --data is given
    #[arg(long)]
    pub no_shared: bool,
    /// Write DIR/results.csv, DIR/report.md and SVG plots (atomically)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also write the Markdown report to FILE (plots linked from --out)
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Comma-separated subset of the precisions (f64 is always run)
    #[arg(long, value_name = "LIST", value_delimiter = ',', ignore_case = true)]
    pub precisions: Vec<Precision>,
    /// Worker threads [default: the number of cores]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub threads: Option<u16>,
    /// Cost table of the MCU harness [default: target/cost/cost.csv of the workspace, or the
    /// committed figures when it is absent]
    #[arg(long, value_name = "FILE")]
    pub cost: Option<PathBuf>,
    /// Print every configuration on stdout, not just the summary
    #[arg(long)]
    pub full: bool,
    /// How to read --data files
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    pub format: FormatArg,
    /// The generic-CSV layout.
    #[command(flatten)]
    pub generic: GenericArgs,
}

/// The flags of the generic CSV layout.
#[derive(Debug, Default, ClapArgs)]
pub struct GenericArgs {
    /// Generic CSV: time column, s [default: t_s]
    #[arg(long, value_name = "NAME")]
    pub time_col: Option<String>,
    /// Generic CSV: accelerometer columns [default: acc_x,acc_y,acc_z]
    #[arg(long, value_name = "X,Y,Z", value_parser = cols::<3>)]
    pub acc_cols: Option<Cols>,
    /// Generic CSV: gyroscope columns [default: gyr_x,gyr_y,gyr_z]
    #[arg(long, value_name = "X,Y,Z", value_parser = cols::<3>)]
    pub gyr_cols: Option<Cols>,
    /// Generic CSV: ground-truth up vector in the sensor frame (cells may be empty)
    #[arg(long, value_name = "X,Y,Z", value_parser = cols::<3>)]
    pub up_cols: Option<Cols>,
    /// Generic CSV: ground-truth sensor-to-earth quaternion, w first (cells may be empty)
    #[arg(long, value_name = "W,X,Y,Z", value_parser = cols::<4>)]
    pub quat_cols: Option<Cols>,
    /// Generic CSV: column with 1 in motion phases (default: every row counts as moving)
    #[arg(long, value_name = "NAME")]
    pub moving_col: Option<String>,
    /// Generic CSV: g | m/s2 | counts:PER_G (raw integer counts) [default: g]
    #[arg(long, value_name = "UNIT", value_parser = unit_arg)]
    pub acc_unit: Option<UnitArg>,
    /// Generic CSV: rad/s | deg/s | counts:PER_DPS (raw integer counts) [default: rad/s]
    #[arg(long, value_name = "UNIT", value_parser = unit_arg)]
    pub gyr_unit: Option<UnitArg>,
    /// Generic CSV: width of signed raw counts in bits [default: 16]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(2..=32))]
    pub count_bits: Option<u8>,
    /// Generic CSV: sensor axes to the estimator's frame, e.g. -y,x,z [default: x,y,z]
    #[arg(long, value_name = "MAP", value_parser = AxisRemap::parse)]
    pub axis_map: Option<AxisRemap>,
    /// Generic CSV: sample rate, Hz (default: from the median time step)
    #[arg(long, value_name = "HZ", value_parser = positive)]
    pub rate: Option<f64>,
}

/// A unit flag: a named unit, or raw counts with their counts per unit.
#[derive(Clone, Debug, PartialEq)]
pub enum UnitArg {
    /// A unit by name (g, m/s2, rad/s, deg/s).
    Named(String),
    /// Raw integer counts, this many per unit.
    Counts(f64),
}

/// Column names given as one comma-separated flag value.
#[derive(Clone, Debug, PartialEq)]
pub struct Cols(pub Vec<String>);

fn cols<const N: usize>(text: &str) -> Result<Cols, String> {
    let v: Vec<String> = text.split(',').map(|s| s.trim().to_owned()).collect();
    if v.len() == N && v.iter().all(|c| !c.is_empty()) {
        Ok(Cols(v))
    } else {
        Err(format!(
            "expected {N} comma-separated column names, got {text:?}"
        ))
    }
}

fn positive(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| format!("{text:?} is not a positive number"))
}

fn unit_arg(text: &str) -> Result<UnitArg, String> {
    match text.strip_prefix("counts:") {
        Some(k) => positive(k).map(UnitArg::Counts),
        None => Ok(UnitArg::Named(text.to_owned())),
    }
}

fn three(v: &[String]) -> [String; 3] {
    [0, 1, 2].map(|i| v.get(i).cloned().unwrap_or_default())
}

impl GenericArgs {
    fn any(&self) -> bool {
        self.time_col.is_some()
            || self.acc_cols.is_some()
            || self.gyr_cols.is_some()
            || self.up_cols.is_some()
            || self.quat_cols.is_some()
            || self.moving_col.is_some()
            || self.acc_unit.is_some()
            || self.gyr_unit.is_some()
            || self.count_bits.is_some()
            || self.axis_map.is_some()
            || self.rate.is_some()
    }

    /// The generic-CSV specification from the flags.
    fn spec(&self) -> anyhow::Result<InputSpec> {
        let bits = self.count_bits.unwrap_or(16);
        let acc_unit = match &self.acc_unit {
            None => AccUnit::G,
            Some(UnitArg::Counts(per_g)) => AccUnit::Counts {
                per_g: *per_g,
                bits,
            },
            Some(UnitArg::Named(u)) => match u.as_str() {
                "g" => AccUnit::G,
                "m/s2" | "m/s^2" | "mps2" => AccUnit::MetresPerSecondSquared,
                _ => bail!("--acc-unit: unknown unit {u:?}"),
            },
        };
        let gyr_unit = match &self.gyr_unit {
            None => GyrUnit::RadPerSecond,
            Some(UnitArg::Counts(per_dps)) => GyrUnit::Counts {
                per_dps: *per_dps,
                bits,
            },
            Some(UnitArg::Named(u)) => match u.as_str() {
                "rad/s" | "rads" => GyrUnit::RadPerSecond,
                "deg/s" | "dps" => GyrUnit::DegPerSecond,
                _ => bail!("--gyr-unit: unknown unit {u:?}"),
            },
        };
        let truth = match (&self.up_cols, &self.quat_cols) {
            (Some(_), Some(_)) => bail!("give --up-cols or --quat-cols, not both"),
            (Some(u), None) => TruthColumns::Up(three(&u.0)),
            (None, Some(q)) => TruthColumns::Quaternion(
                [0, 1, 2, 3].map(|i| q.0.get(i).cloned().unwrap_or_default()),
            ),
            (None, None) => bail!("generic CSV needs ground truth: give --up-cols or --quat-cols"),
        };
        let default3 = |v: &Option<Cols>, d: [&str; 3]| {
            v.as_ref().map_or(d.map(str::to_owned), |c| three(&c.0))
        };
        Ok(InputSpec {
            time: self.time_col.clone().unwrap_or_else(|| "t_s".into()),
            acc: default3(&self.acc_cols, ["acc_x", "acc_y", "acc_z"]),
            gyr: default3(&self.gyr_cols, ["gyr_x", "gyr_y", "gyr_z"]),
            truth,
            moving: self.moving_col.clone(),
            acc_unit,
            gyr_unit,
            remap: self.axis_map.unwrap_or(AxisRemap::IDENTITY),
            rate_hz: self.rate,
        })
    }
}

fn shown(p: &Path) -> String {
    std::fs::canonicalize(p)
        .unwrap_or_else(|_| p.to_path_buf())
        .display()
        .to_string()
}

/// The recordings, and the lines describing which inputs were used or skipped.
fn inputs(a: &Args) -> anyhow::Result<(Vec<Recording>, Vec<String>)> {
    let mut recs = Vec::new();
    let mut log = Vec::new();
    if a.no_embedded {
        log.push("skipped: the embedded BROAD trial 08 excerpt (--no-embedded)".to_string());
    } else {
        let r = data::embedded()?;
        log.push(format!(
            "used: {} — {}, {} rows",
            r.name,
            r.source,
            r.rows.len()
        ));
        recs.push(r);
    }
    // With --format auto, BROAD headers are read as BROAD and other files with the generic
    // flags (when some are given).
    let format = match a.format {
        FormatArg::Broad => Some(Format::Broad),
        FormatArg::Generic => Some(Format::Generic(Box::new(a.generic.spec()?))),
        FormatArg::Auto => None,
    };
    let generic = match (&format, a.generic.any()) {
        (None, true) => Some(Format::Generic(Box::new(a.generic.spec()?))),
        _ => None,
    };
    // Each path with the name it is shown under.
    let mut paths: Vec<(PathBuf, String)> = Vec::new();
    if a.data.is_empty() {
        if a.no_shared {
            log.push("skipped: ../shared/data/broad (--no-shared)".into());
        } else if let Some(dir) = inclino_data::find_broad_dir() {
            eprintln!("input directory: {}", shown(&dir));
            log.push("used: the BROAD trials in ../shared/data/broad beside the repository".into());
            for p in data::expand_path(&dir)? {
                let name = p
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                paths.push((p, format!("../shared/data/broad/{name}")));
            }
        } else {
            log.push(
                "skipped: ../shared/data/broad — not found beside the repository (nor \
                 INCLINO_BROAD_DIR); give --data to add recordings"
                    .into(),
            );
        }
    } else {
        log.push("not looked for: ../shared/data/broad (--data given)".into());
        for g in &a.data {
            let found = data::expand_path(g)?;
            if found.is_empty() {
                bail!("{}: no .csv files in this directory", g.display());
            }
            paths.extend(found.into_iter().map(|p| {
                let d = p.display().to_string();
                (p, d)
            }));
        }
    }
    for (p, display) in paths {
        let f = match &format {
            Some(f) => Some(f.clone()),
            None => {
                let head = std::fs::read_to_string(&p)
                    .ok()
                    .and_then(|t| t.lines().next().map(str::to_owned))
                    .unwrap_or_default();
                if data::is_broad_header(&head) {
                    Some(Format::Broad)
                } else {
                    generic.clone()
                }
            }
        };
        let r = data::read_file(&p, f.as_ref())?;
        log.push(format!(
            "used: {} — {display}, {} rows ({} with truth, {} moving with truth)",
            r.name,
            r.rows.len(),
            r.rows_with_truth(),
            r.moving_rows_with_truth()
        ));
        recs.push(r);
    }
    if recs.is_empty() {
        bail!("no recordings to study");
    }
    if recs.len() > 1 {
        for r in recs.iter_mut().filter(|r| r.name == data::EMBEDDED_NAME) {
            r.pooled = false;
        }
    }
    Ok((recs, log))
}

fn relative_dir(report: &Path, out: &Path) -> String {
    let base = report
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let (b, o) = (
        std::fs::canonicalize(base).unwrap_or_else(|_| base.to_path_buf()),
        std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf()),
    );
    match o.strip_prefix(&b) {
        Ok(rel) if !rel.as_os_str().is_empty() => rel.display().to_string(),
        _ => o.display().to_string(),
    }
}

fn quoted(a: &str) -> String {
    if a.is_empty() || a.contains(|c: char| c.is_whitespace() || "\"'$`\\".contains(c)) {
        format!("'{}'", a.replace('\'', "'\\''"))
    } else {
        a.to_owned()
    }
}

/// Host time per step of the harness's modes in every precision, on `rec`.
fn host_timings(rec: &Recording, precisions: &[Precision]) -> Vec<HostTiming> {
    let mut v = Vec::new();
    for &p in precisions {
        for (mode, variant) in configs::harness_modes() {
            v.push(HostTiming {
                precision: p,
                mode,
                ns_per_step: configs::host_ns_per_step(rec, p, &variant, 5),
            });
        }
    }
    v
}

/// Runs the tool with parsed flags; `argv` (program name first) is quoted in the report.
pub fn run(a: Args, argv: &[String]) -> anyhow::Result<()> {
    let threads = match a.threads {
        Some(t) => usize::from(t),
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let precisions: Vec<Precision> = if a.precisions.is_empty() {
        Precision::ALL.to_vec()
    } else {
        Precision::ALL
            .into_iter()
            .filter(|p| *p == Precision::F64 || a.precisions.contains(p))
            .collect()
    };
    // Check the output paths before the work, so a typo costs nothing.
    if let Some(r) = &a.report {
        let parent = r.parent().filter(|p| !p.as_os_str().is_empty());
        if parent.is_some_and(|p| !p.is_dir()) {
            bail!("--report {}: its directory does not exist", r.display());
        }
    }
    let (recs, log) = inputs(&a)?;
    for l in &log {
        eprintln!("input {l}");
    }
    let cost = match &a.cost {
        Some(p) => cost::load(p, &p.display().to_string(), true)?,
        None => cost::load(
            &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/cost/cost.csv"),
            "target/cost/cost.csv",
            false,
        )?,
    };

    let jobs = study::jobs(recs.len(), &precisions);
    eprintln!(
        "running {} configurations × {} recordings = {} runs on {threads} threads",
        jobs.len() / recs.len(),
        recs.len(),
        jobs.len()
    );
    let start = Instant::now();
    let results = study::run_all(&recs, &jobs, threads)?;
    let seconds = start.elapsed().as_secs_f64();
    eprintln!("done in {seconds:.1} s");
    let host_rec = &recs[0];
    let host = host_timings(host_rec, &precisions);
    let host_recording = host_rec.name.clone();

    let lines = model::lines(&recs, &results);
    let command = format!(
        "cargo run --release -p inclino-study --{}",
        argv.iter()
            .skip(1)
            .map(|x| format!(" {}", quoted(x)))
            .collect::<String>()
    );
    let outcome = Outcome {
        recs,
        lines,
        results,
        inputs: log,
        command,
        cost,
        host,
        host_recording,
        threads,
        seconds,
    };
    print!("{}", report::stdout_table(&outcome, a.full));

    let csv = model::results_csv(&outcome.lines)?;
    if let Some(dir) = &a.out {
        let md = report::markdown(&outcome, Some("."));
        crate::output::write_out_dir(&outcome, dir, &csv, &md)
            .with_context(|| format!("--out {}", dir.display()))?;
        eprintln!(
            "wrote {0}/results.csv, {0}/report.md and SVG plots",
            dir.display()
        );
    }
    if let Some(r) = &a.report {
        let rel = a.out.as_ref().map(|d| relative_dir(r, d));
        let md = report::markdown(&outcome, rel.as_deref());
        crate::output::write_file_atomic(r, &md)?;
        eprintln!("wrote {}", r.display());
    }
    Ok(())
}
