//! The cost table of the MCU cycle harness (`target/cost/cost.csv`, or the committed figures
//! when it is absent), its join with the measured accuracy, and the choice per chip.

use std::path::Path;

use serde::Deserialize;

use crate::configs::{self, Precision, Variant};
use crate::model::{self, Outcome};
use crate::peers::Peer;
use crate::study::Method;

/// The cost-table header the MCU harness writes.
pub const COST_HEADER: &str = "chip,precision,mode,metric,per_step,flash_bytes,ram_bytes";

/// The committed copy of the harness's per-step figures (its first line, a `#` comment, says
/// where they come from).
pub const COMMITTED: &str = include_str!("../data/cost-committed.csv");

/// One row of the cost table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct CostRow {
    /// `cortex-m0`, `atmega328p`, `atmega1284p`, `rv32imc`.
    pub chip: String,
    /// A precision's name, possibly with a build variant (`f32+avr-libc`).
    pub precision: String,
    /// The mode's name, or `prim: ...` for a single primitive.
    pub mode: String,
    /// `cycles` or `insns`.
    pub metric: String,
    /// Mean per step (or per call).
    pub per_step: f64,
    /// Flash growth over the base image, B.
    pub flash_bytes: Option<i64>,
    /// RAM growth over the base image, B.
    pub ram_bytes: Option<i64>,
}

/// Where the figures come from.
#[derive(Clone, Debug, PartialEq)]
pub enum CostSource {
    /// A cost table written by the harness.
    Measured {
        /// Its path as shown.
        path: String,
    },
    /// The committed copy, because the harness's table was not found.
    Committed {
        /// The path looked at.
        looked_at: String,
        /// The provenance line of the copy.
        provenance: String,
    },
}

/// The cost table as read.
#[derive(Clone, Debug)]
pub struct CostTable {
    /// Where it comes from.
    pub source: CostSource,
    /// Its rows.
    pub rows: Vec<CostRow>,
}

fn parse(text: &str, file: &str) -> Result<Vec<CostRow>, inclino_data::Error> {
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = r
        .headers()
        .map_err(|e| inclino_data::Error::from_csv(file, &e))?;
    let found = header.iter().collect::<Vec<_>>().join(",");
    if found != COST_HEADER {
        // The header is the first line that is not a comment.
        let line = text
            .lines()
            .position(|l| !l.starts_with('#'))
            .map(|i| i as u64 + 1);
        return Err(inclino_data::Error::new(
            file,
            line,
            format!("unexpected header {found:?} (expected {COST_HEADER:?})"),
        ));
    }
    r.deserialize()
        .map(|row| row.map_err(|e| inclino_data::Error::from_csv(file, &e)))
        .collect()
}

/// Reads the cost table at `path`. When it does not exist and `required` is false, the
/// committed figures stand in (and say so); a table that exists but is malformed is an error
/// naming its line.
pub fn load(path: &Path, shown: &str, required: bool) -> anyhow::Result<CostTable> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(CostTable {
            source: CostSource::Measured {
                path: shown.to_owned(),
            },
            rows: parse(&text, shown)?,
        }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound && !required => Ok(committed(shown)?),
        Err(e) => Err(anyhow::anyhow!("{shown}: cannot read: {e}")),
    }
}

/// The committed figures, standing in for the table looked for at `looked_at`.
pub fn committed(looked_at: &str) -> Result<CostTable, inclino_data::Error> {
    let provenance = COMMITTED
        .lines()
        .next()
        .and_then(|l| l.strip_prefix('#'))
        .unwrap_or("")
        .trim()
        .to_owned();
    Ok(CostTable {
        source: CostSource::Committed {
            looked_at: looked_at.to_owned(),
            provenance,
        },
        rows: parse(COMMITTED, "inclino-study/data/cost-committed.csv")?,
    })
}

/// The peers the harness times, under the `mode` names of its table (it runs them in f32 at the
/// `ahrs` crate's default gains).
pub fn harness_peers() -> [(&'static str, Peer); 2] {
    [
        ("ahrs Madgwick IMU", Peer::Madgwick { beta: 0.1 }),
        ("ahrs Mahony IMU", Peer::Mahony { kp: 0.5, ki: 0.0 }),
    ]
}

/// The precision a cost row's `precision` names: the name itself, or the name followed by a
/// build variant after `+`.
fn precision_of(row: &CostRow) -> Option<Precision> {
    Precision::ALL.into_iter().find(|p| {
        row.precision == p.name()
            || row
                .precision
                .strip_prefix(p.name())
                .is_some_and(|rest| rest.starts_with('+'))
    })
}

/// The study's method a cost row times, if it times a whole step the study also ran.
pub fn method_of(row: &CostRow) -> Option<Method> {
    if let Some((_, v)) = configs::harness_modes()
        .into_iter()
        .find(|(name, _)| *name == row.mode)
    {
        return precision_of(row).map(|p| Method::Inclino(p, v));
    }
    harness_peers()
        .into_iter()
        .find(|(name, _)| *name == row.mode)
        .map(|(_, peer)| Method::Peer(peer))
}

/// A cost row with the accuracy of its method.
#[derive(Clone, Debug)]
pub struct Joined<'a> {
    /// The cost row.
    pub cost: &'a CostRow,
    /// The method it times.
    pub method: Method,
    /// RMSE over the moving rows, degrees (NaN if the study did not run it).
    pub rmse_deg: f64,
    /// Deviation from f64, RMS, degrees (`None` for f64 itself and for peers).
    pub dev_deg: Option<f64>,
}

/// The cost rows that time a whole step, each with the accuracy of its method on `trial`; and
/// the number of rows left out (single primitives, or modes the study has no run of).
pub fn join<'a>(o: &'a Outcome, trial: &str) -> (Vec<Joined<'a>>, usize) {
    let mut rows = Vec::new();
    let mut skipped = 0;
    for c in &o.cost.rows {
        let Some(method) = method_of(c) else {
            skipped += 1;
            continue;
        };
        let st = model::stats(&o.lines, trial, &method);
        rows.push(Joined {
            cost: c,
            method,
            rmse_deg: st.map_or(f64::NAN, |s| s.moving.rms()),
            dev_deg: st.and_then(|s| s.dev).map(|d| d.rms()),
        });
    }
    (rows, skipped)
}

/// The accuracy tolerance of the choice: a candidate is as good as the best when its RMSE is
/// within the larger of these of the best's.
pub const TOLERANCE_DEG: f64 = 0.05;
/// Relative part of the tolerance (of the best RMSE).
pub const TOLERANCE_REL: f64 = 0.05;

/// How far above the best RMSE a candidate may be.
pub fn tolerance(best_rmse: f64) -> f64 {
    TOLERANCE_DEG.max(TOLERANCE_REL * best_rmse)
}

/// A chip the report chooses for.
#[derive(Clone, Copy, Debug)]
pub struct Chip {
    /// Its name in the report.
    pub name: &'static str,
    /// The `chip` values of the cost table that measure it (the ATmega328P's figures are
    /// measured on the ATmega1284P model when an image does not fit its flash).
    pub cost_chips: &'static [&'static str],
    /// The metric compared.
    pub metric: &'static str,
}

/// The MCUs of the cost table.
pub const CHIPS: [Chip; 3] = [
    Chip {
        name: "Cortex-M0",
        cost_chips: &["cortex-m0"],
        metric: "cycles",
    },
    Chip {
        name: "ATmega328P",
        cost_chips: &["atmega328p", "atmega1284p"],
        metric: "cycles",
    },
    Chip {
        name: "RV32IMC",
        cost_chips: &["rv32imc"],
        metric: "insns",
    },
];

/// One option on a chip: a precision (with its build variant) and mode, its cost and accuracy.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Precision as the cost table names it (e.g. `f32+avr-libc`).
    pub precision: String,
    /// The mode's name.
    pub mode: String,
    /// Cost per step in the chip's metric (ns on the host).
    pub per_step: f64,
    /// Flash growth, B, if known.
    pub flash_bytes: Option<i64>,
    /// Whether it was measured on a stand-in chip (the ATmega1284P for the ATmega328P).
    pub stand_in: Option<String>,
    /// RMSE over the moving rows, degrees.
    pub rmse_deg: f64,
}

/// The choice on one chip.
#[derive(Clone, Debug)]
pub struct Choice {
    /// The chip's name.
    pub chip: &'static str,
    /// What the cost is counted in.
    pub metric: &'static str,
    /// The most accurate candidate.
    pub best: Candidate,
    /// The cheapest candidate within [`tolerance`] of the best.
    pub pick: Candidate,
    /// How many candidates there were, and how many were within the tolerance.
    pub candidates: (usize, usize),
}

/// The cheapest candidate within the tolerance of the most accurate (ties: the more accurate);
/// the most accurate itself is, among equals, the cheapest.
pub fn choose(
    chip: &'static str,
    metric: &'static str,
    candidates: Vec<Candidate>,
) -> Option<Choice> {
    let valid: Vec<Candidate> = candidates
        .into_iter()
        .filter(|c| c.rmse_deg.is_finite() && c.per_step.is_finite())
        .collect();
    let best = valid
        .iter()
        .min_by(|a, b| {
            a.rmse_deg
                .total_cmp(&b.rmse_deg)
                .then(a.per_step.total_cmp(&b.per_step))
        })?
        .clone();
    let limit = best.rmse_deg + tolerance(best.rmse_deg);
    let within: Vec<&Candidate> = valid.iter().filter(|c| c.rmse_deg <= limit).collect();
    let pick = within
        .iter()
        .min_by(|a, b| {
            a.per_step
                .total_cmp(&b.per_step)
                .then(a.rmse_deg.total_cmp(&b.rmse_deg))
        })
        .map(|c| (*c).clone())?;
    Some(Choice {
        chip,
        metric,
        best,
        pick,
        candidates: (valid.len(), within.len()),
    })
}

/// The inclino candidates of a chip from the joined table: each precision × mode of the
/// harness once, on the chip itself where measured there, else on its stand-in.
pub fn chip_candidates(chip: &Chip, joined: &[Joined<'_>]) -> Vec<Candidate> {
    let mut out: Vec<Candidate> = Vec::new();
    for cc in chip.cost_chips {
        for j in joined.iter().filter(|j| {
            j.cost.chip == *cc
                && j.cost.metric == chip.metric
                && matches!(j.method, Method::Inclino(..))
        }) {
            if out
                .iter()
                .any(|c| c.precision == j.cost.precision && c.mode == j.cost.mode)
            {
                continue;
            }
            out.push(Candidate {
                precision: j.cost.precision.clone(),
                mode: j.cost.mode.clone(),
                per_step: j.cost.per_step,
                flash_bytes: j.cost.flash_bytes,
                stand_in: (*cc != chip.cost_chips[0]).then(|| (*cc).to_owned()),
                rmse_deg: j.rmse_deg,
            });
        }
    }
    out
}

/// The host's candidates: the study's own timing of each precision × mode.
pub fn host_candidates(o: &Outcome, trial: &str) -> Vec<Candidate> {
    o.host
        .iter()
        .filter_map(|h| {
            let ns = h.ns_per_step.as_ref().ok()?;
            let v: Variant = configs::harness_modes()
                .into_iter()
                .find(|(n, _)| *n == h.mode)?
                .1;
            let st = model::stats(&o.lines, trial, &Method::Inclino(h.precision, v))?;
            Some(Candidate {
                precision: h.precision.name().to_owned(),
                mode: h.mode.to_owned(),
                per_step: *ns,
                flash_bytes: None,
                stand_in: None,
                rmse_deg: st.moving.rms(),
            })
        })
        .collect()
}

/// The choice on every chip of the cost table and on the host, from accuracy on `trial`.
pub fn choices(o: &Outcome, trial: &str) -> Vec<Choice> {
    let (joined, _) = join(o, trial);
    let mut v: Vec<Choice> = CHIPS
        .iter()
        .filter_map(|c| choose(c.name, c.metric, chip_candidates(c, &joined)))
        .collect();
    v.extend(choose("host", "ns", host_candidates(o, trial)));
    v
}
