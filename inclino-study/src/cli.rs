//! The command line.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Arg, ArgAction, ArgMatches, Command};

use crate::data::{self, AccUnit, AxisRemap, Format, GyrUnit, InputSpec, Recording, TruthColumns};
use crate::report::{self, Outcome};
use crate::study::{self, Precision};

const ABOUT: &str = "Accuracy study of inclino on real IMU recordings: inclination error \
against ground truth and deviation from f64, for every precision (f64, f32, I16F16, I4F28, \
I4F12), form (SinTan, CotSec) and option, beside Madgwick, Mahony, accelerometer-only and \
gyro-only peers.";

const AFTER: &str =
    "Inputs: the embedded excerpt of BROAD trial 08 always (unless --no-embedded); \
plus, when no --data is given, the BROAD trials in ../shared/data/broad beside the repository \
if that directory exists. Files whose header is BROAD's are read as BROAD (m/s², rad/s, gt_up, \
moving, 285.714 Hz); other files as generic CSV with the column and unit flags.";

fn command() -> Command {
    let flag = |id: &'static str, help: &'static str| {
        Arg::new(id).long(id).action(ArgAction::SetTrue).help(help)
    };
    let val = |id: &'static str, name: &'static str, help: &'static str| {
        Arg::new(id).long(id).value_name(name).help(help)
    };
    Command::new("inclino-study")
        .about(ABOUT)
        .after_help(AFTER)
        .arg(
            Arg::new("data")
                .long("data")
                .value_name("FILE_OR_DIR")
                .action(ArgAction::Append)
                .help("A recording, or a directory of .csv recordings (repeatable)"),
        )
        .arg(flag(
            "no-embedded",
            "Do not study the embedded BROAD excerpt",
        ))
        .arg(flag(
            "no-shared",
            "Do not look for ../shared/data/broad when no --data is given",
        ))
        .arg(val(
            "out",
            "DIR",
            "Write DIR/results.csv, DIR/report.md and SVG plots (atomically)",
        ))
        .arg(val(
            "report",
            "FILE",
            "Also write the Markdown report to FILE (plots linked from --out)",
        ))
        .arg(val(
            "precisions",
            "LIST",
            "Comma-separated subset of f64,f32,I16F16,I4F28,I4F12 (f64 is always run)",
        ))
        .arg(val(
            "threads",
            "N",
            "Worker threads (default: the number of cores)",
        ))
        .arg(val(
            "cost",
            "FILE",
            "Cost table of the MCU harness (default: target/cost/cost.csv of the workspace)",
        ))
        .arg(flag(
            "full",
            "Print every configuration on stdout, not just the summary",
        ))
        .arg(val(
            "format",
            "auto|broad|generic",
            "How to read --data files (default auto: BROAD if the header is BROAD's)",
        ))
        .arg(val(
            "time-col",
            "NAME",
            "Generic CSV: time column, s [default: t_s]",
        ))
        .arg(val(
            "acc-cols",
            "X,Y,Z",
            "Generic CSV: accelerometer columns [default: acc_x,acc_y,acc_z]",
        ))
        .arg(val(
            "gyr-cols",
            "X,Y,Z",
            "Generic CSV: gyroscope columns [default: gyr_x,gyr_y,gyr_z]",
        ))
        .arg(val(
            "up-cols",
            "X,Y,Z",
            "Generic CSV: ground-truth up vector in the sensor frame (cells may be empty)",
        ))
        .arg(val(
            "quat-cols",
            "W,X,Y,Z",
            "Generic CSV: ground-truth sensor-to-earth quaternion, w first (cells may be empty)",
        ))
        .arg(val(
            "moving-col",
            "NAME",
            "Generic CSV: column with 1 in motion phases (default: every row counts as moving)",
        ))
        .arg(val(
            "acc-unit",
            "UNIT",
            "Generic CSV: g | m/s2 | counts:PER_G (raw integer counts) [default: g]",
        ))
        .arg(val(
            "gyr-unit",
            "UNIT",
            "Generic CSV: rad/s | deg/s | counts:PER_DPS (raw integer counts) [default: rad/s]",
        ))
        .arg(val(
            "count-bits",
            "N",
            "Generic CSV: width of signed raw counts in bits [default: 16]",
        ))
        .arg(val(
            "axis-map",
            "MAP",
            "Generic CSV: sensor axes to the estimator's frame, e.g. -y,x,z [default: x,y,z]",
        ))
        .arg(val(
            "rate",
            "HZ",
            "Generic CSV: sample rate (default: from the median time step)",
        ))
}

fn cols<const N: usize>(text: &str, what: &str) -> Result<[String; N], String> {
    let v: Vec<String> = text.split(',').map(|s| s.trim().to_owned()).collect();
    v.try_into()
        .map_err(|_| format!("{what}: expected {N} comma-separated column names, got {text:?}"))
}

fn parse_f64(text: &str, what: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| format!("{what}: {text:?} is not a positive number"))
}

const GENERIC_FLAGS: [&str; 11] = [
    "time-col",
    "acc-cols",
    "gyr-cols",
    "up-cols",
    "quat-cols",
    "moving-col",
    "acc-unit",
    "gyr-unit",
    "count-bits",
    "axis-map",
    "rate",
];

/// The generic-CSV specification from the flags.
fn generic_spec(m: &ArgMatches) -> Result<InputSpec, String> {
    let get = |id: &str| m.get_one::<String>(id).map(String::as_str);
    let bits: u8 = match get("count-bits") {
        Some(b) => b
            .parse()
            .map_err(|_| format!("--count-bits: {b:?} is not a bit width"))?,
        None => 16,
    };
    let acc_unit = match get("acc-unit").unwrap_or("g") {
        "g" => AccUnit::G,
        "m/s2" | "m/s^2" | "mps2" => AccUnit::MetresPerSecondSquared,
        u => match u.strip_prefix("counts:") {
            Some(k) => AccUnit::Counts {
                per_g: parse_f64(k, "--acc-unit counts")?,
                bits,
            },
            None => return Err(format!("--acc-unit: unknown unit {u:?}")),
        },
    };
    let gyr_unit = match get("gyr-unit").unwrap_or("rad/s") {
        "rad/s" | "rads" => GyrUnit::RadPerSecond,
        "deg/s" | "dps" => GyrUnit::DegPerSecond,
        u => match u.strip_prefix("counts:") {
            Some(k) => GyrUnit::Counts {
                per_dps: parse_f64(k, "--gyr-unit counts")?,
                bits,
            },
            None => return Err(format!("--gyr-unit: unknown unit {u:?}")),
        },
    };
    let truth = match (get("up-cols"), get("quat-cols")) {
        (Some(_), Some(_)) => return Err("give --up-cols or --quat-cols, not both".into()),
        (Some(u), None) => TruthColumns::Up(cols(u, "--up-cols")?),
        (None, Some(q)) => TruthColumns::Quaternion(cols(q, "--quat-cols")?),
        (None, None) => {
            return Err("generic CSV needs ground truth: give --up-cols or --quat-cols".into())
        }
    };
    Ok(InputSpec {
        time: get("time-col").unwrap_or("t_s").to_owned(),
        acc: cols(get("acc-cols").unwrap_or("acc_x,acc_y,acc_z"), "--acc-cols")?,
        gyr: cols(get("gyr-cols").unwrap_or("gyr_x,gyr_y,gyr_z"), "--gyr-cols")?,
        truth,
        moving: get("moving-col").map(str::to_owned),
        acc_unit,
        gyr_unit,
        remap: match get("axis-map") {
            Some(a) => AxisRemap::parse(a)?,
            None => AxisRemap::IDENTITY,
        },
        rate_hz: get("rate").map(|r| parse_f64(r, "--rate")).transpose()?,
    })
}

/// Candidate locations of the shared BROAD trials.
pub fn default_broad_dirs() -> Vec<PathBuf> {
    let mut v = vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/broad")];
    if let Ok(cwd) = std::env::current_dir() {
        v.push(cwd.join("../shared/data/broad"));
    }
    v
}

fn shown(p: &Path) -> String {
    std::fs::canonicalize(p)
        .unwrap_or_else(|_| p.to_path_buf())
        .display()
        .to_string()
}

/// Gathers the recordings and the lines describing which inputs were used or skipped.
fn inputs(m: &ArgMatches) -> Result<(Vec<Recording>, Vec<String>), String> {
    let mut recs = Vec::new();
    let mut log = Vec::new();
    if m.get_flag("no-embedded") {
        log.push("skipped: the embedded BROAD trial 08 excerpt (--no-embedded)".to_string());
    } else {
        let r = data::embedded().map_err(|e| e.to_string())?;
        log.push(format!(
            "used: {} — {}, {} rows",
            r.name,
            r.source,
            r.rows.len()
        ));
        recs.push(r);
    }
    let format = m
        .get_one::<String>("format")
        .map_or("auto", String::as_str)
        .to_owned();
    let any_generic = GENERIC_FLAGS.iter().any(|f| m.contains_id(f));
    let spec = match format.as_str() {
        "broad" => Some(Format::Broad),
        "generic" => Some(Format::Generic(Box::new(generic_spec(m)?))),
        "auto" => None,
        other => return Err(format!("--format: unknown format {other:?}")),
    };
    let generic = if any_generic && spec.is_none() {
        Some(Format::Generic(Box::new(generic_spec(m)?)))
    } else {
        None
    };
    let given: Vec<PathBuf> = m
        .get_many::<String>("data")
        .map(|v| v.map(PathBuf::from).collect())
        .unwrap_or_default();
    // Each path with the name it is shown under.
    let mut paths: Vec<(PathBuf, String)> = Vec::new();
    if given.is_empty() {
        if m.get_flag("no-shared") {
            log.push("skipped: ../shared/data/broad (--no-shared)".into());
        } else {
            let cands = default_broad_dirs();
            match cands.iter().find(|p| p.is_dir()) {
                Some(dir) => {
                    eprintln!("input directory: {}", shown(dir));
                    log.push("used: the BROAD trials in ../shared/data/broad beside the repository".into());
                    for p in data::expand_path(dir).map_err(|e| e.to_string())? {
                        let name = p
                            .file_name()
                            .map(|n| n.to_string_lossy().into_owned())
                            .unwrap_or_default();
                        paths.push((p, format!("../shared/data/broad/{name}")));
                    }
                }
                None => log.push(format!(
                    "skipped: ../shared/data/broad — not found (looked in {}); give --data to add recordings",
                    cands
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            }
        }
    } else {
        log.push("not looked for: ../shared/data/broad (--data given)".into());
        for g in &given {
            let found = data::expand_path(g).map_err(|e| e.to_string())?;
            if found.is_empty() {
                return Err(format!("{}: no .csv files in this directory", g.display()));
            }
            paths.extend(found.into_iter().map(|p| {
                let d = p.display().to_string();
                (p, d)
            }));
        }
    }
    for (p, display) in paths {
        // With --format auto, BROAD headers are read as BROAD and other files with the
        // generic flags.
        let text_spec = match (&spec, &generic) {
            (Some(s), _) => Some(s.clone()),
            (None, g) => {
                let head = std::fs::read_to_string(&p)
                    .ok()
                    .and_then(|t| t.lines().next().map(str::to_owned))
                    .unwrap_or_default();
                if data::is_broad_header(&head) {
                    None
                } else {
                    g.clone()
                }
            }
        };
        let r = data::read_file(&p, text_spec.as_ref()).map_err(|e| e.to_string())?;
        log.push(format!(
            "used: {} — {}, {} rows ({} with truth, {} moving with truth)",
            r.name,
            display,
            r.rows.len(),
            r.rows_with_truth(),
            r.moving_rows_with_truth()
        ));
        recs.push(r);
    }
    if recs.is_empty() {
        return Err("no recordings to study".into());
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

/// Runs the tool on `args` (as from `std::env::args`, program name first).
pub fn main(args: &[String]) -> Result<(), String> {
    let m = match command().try_get_matches_from(args) {
        Ok(m) => m,
        Err(e) => {
            // --help and --version print and succeed; real errors are reported by clap.
            let _ = e.print();
            if e.use_stderr() {
                return Err("invalid arguments".into());
            }
            return Ok(());
        }
    };
    let threads = match m.get_one::<String>("threads") {
        Some(t) => t
            .parse::<usize>()
            .ok()
            .filter(|n| *n > 0)
            .ok_or_else(|| format!("--threads: {t:?} is not a positive integer"))?,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let precisions: Vec<Precision> = match m.get_one::<String>("precisions") {
        Some(list) => {
            let mut v = vec![Precision::F64];
            for p in list.split(',') {
                let p = crate::configs::parse_precision(p)
                    .ok_or_else(|| format!("--precisions: unknown {p:?}"))?;
                if !v.contains(&p) {
                    v.push(p);
                }
            }
            v
        }
        None => Precision::ALL.to_vec(),
    };
    // Check the output paths before the work, so a typo costs nothing.
    let out_dir = m.get_one::<String>("out").map(PathBuf::from);
    let report_path = m.get_one::<String>("report").map(PathBuf::from);
    if let Some(r) = &report_path {
        let parent = r.parent().filter(|p| !p.as_os_str().is_empty());
        if parent.is_some_and(|p| !p.is_dir()) {
            return Err(format!(
                "--report {}: its directory does not exist",
                r.display()
            ));
        }
    }

    let (recs, log) = inputs(&m)?;
    for l in &log {
        eprintln!("input {l}");
    }
    let cost_path = m
        .get_one::<String>("cost")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target/cost/cost.csv")
        });
    let cost = report::read_cost(&cost_path);
    let mut cost = cost;
    cost.path = if m.contains_id("cost") {
        cost_path.display().to_string()
    } else {
        "target/cost/cost.csv".into()
    };

    let jobs = study::jobs(recs.len(), &precisions);
    eprintln!(
        "running {} configurations × {} recordings = {} runs on {threads} threads",
        jobs.len() / recs.len(),
        recs.len(),
        jobs.len()
    );
    let start = Instant::now();
    let results = study::run_all(&recs, &jobs, threads).map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    eprintln!("done in {seconds:.1} s");

    let lines = report::lines(&recs, &results);
    let command = format!(
        "cargo run --release -p inclino-study --{}",
        args.iter()
            .skip(1)
            .map(|a| format!(" {}", quoted(a)))
            .collect::<String>()
    );
    let outcome = Outcome {
        recs,
        lines,
        results,
        inputs: log,
        command,
        cost,
        threads,
        seconds,
    };
    print!("{}", report::stdout_table(&outcome, m.get_flag("full")));

    let csv = report::results_csv(&outcome.lines);
    if let Some(dir) = &out_dir {
        let md = report::markdown(&outcome, Some("."));
        crate::output::write_out_dir(&outcome, dir, &csv, &md)?;
        eprintln!(
            "wrote {0}/results.csv, {0}/report.md and SVG plots",
            dir.display()
        );
    }
    if let Some(r) = &report_path {
        let rel = out_dir.as_ref().map(|d| relative_dir(r, d));
        let md = report::markdown(&outcome, rel.as_deref());
        crate::output::write_file_atomic(r, &md)?;
        eprintln!("wrote {}", r.display());
    }
    Ok(())
}
