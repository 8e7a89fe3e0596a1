//! An independent f64 implementation of the article's estimator (issue 5's cross-check), written
//! from /work/shared/reference/algorithm.md without the library or the tool's code, checked
//! against the inclination RMSEs published in the issue.
//!
//! Needs the BROAD trials in `../shared/data/broad` (beside the repository) or in the directory
//! named by `INCLINO_BROAD_DIR`; without them the test prints that it skipped and passes.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::PathBuf;

/// The published numbers: trial file prefix and inclination RMSE over moving rows (°).
const PUBLISHED: [(&str, f64); 5] = [
    ("01_", 5.129),
    ("08_", 18.297),
    ("24_", 6.700),
    ("15_", 60.980),
    ("28_", 36.054),
];

/// One BROAD row, as read here: acc (any unit), gyro rad/s, truth up, moving.
struct Sample {
    acc: [f64; 3],
    gyr: [f64; 3],
    up: Option<[f64; 3]>,
    moving: bool,
}

/// Where the BROAD trials are, if present.
fn broad_dir() -> Option<PathBuf> {
    let candidates = [
        std::env::var_os("INCLINO_BROAD_DIR").map(PathBuf::from),
        Some(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/broad")),
    ];
    candidates.into_iter().flatten().find(|p| p.is_dir())
}

/// The trial file whose name starts with `prefix`.
fn trial_path(dir: &std::path::Path, prefix: &str) -> PathBuf {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy().into_owned();
            n.starts_with(prefix) && n.ends_with(".csv")
        })
        .collect();
    v.sort();
    v.into_iter().next().expect("trial file")
}

/// A minimal BROAD reader (by header name), separate from the tool's parser.
fn read_broad(path: &std::path::Path) -> Vec<Sample> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|c| *c == n).unwrap();
    let (ax, gx, ux, mv) = (col("acc_x"), col("gyr_x"), col("gt_up_x"), col("moving"));
    lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let f = |k: usize| c[k].parse::<f64>().unwrap();
            let up = if c[ux].is_empty() {
                None
            } else {
                Some([f(ux), f(ux + 1), f(ux + 2)])
            };
            Sample {
                acc: [f(ax), f(ax + 1), f(ax + 2)],
                gyr: [f(gx), f(gx + 1), f(gx + 2)],
                up,
                moving: c[mv] == "1",
            }
        })
        .collect()
}

fn normalized(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The article, form A, in f64: returns Rest(n) for every row.
fn article_form_a(samples: &[Sample], w_gyro: f64, t: f64, threshold: f64) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(samples.len());
    let mut rest = normalized(samples[0].acc);
    out.push(rest);
    for s in &samples[1..] {
        let racc = normalized(s.acc);
        let rate_axz = -s.gyr[1];
        let rate_ayz = s.gyr[0];
        let rgyro = if rest[2].abs() < threshold {
            rest
        } else {
            let axz = rest[0].atan2(rest[2]) + rate_axz * t;
            let ayz = rest[1].atan2(rest[2]) + rate_ayz * t;
            if axz.cos().abs() < threshold || ayz.cos().abs() < threshold {
                rest
            } else {
                let rx = axz.sin() / (1.0 + axz.cos().powi(2) * ayz.tan().powi(2)).sqrt();
                let ry = ayz.sin() / (1.0 + ayz.cos().powi(2) * axz.tan().powi(2)).sqrt();
                let rz = rest[2].signum() * (1.0 - rx * rx - ry * ry).max(0.0).sqrt();
                [rx, ry, rz]
            }
        };
        let mixed = [0, 1, 2].map(|i| (racc[i] + w_gyro * rgyro[i]) / (1.0 + w_gyro));
        rest = normalized(mixed);
        out.push(rest);
    }
    out
}

/// Angle between two unit-ish vectors in degrees (acos of the clamped normalised dot product:
/// a different formula from the tool's atan2 on purpose).
fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (a, b) = (normalized(a), normalized(b));
    let d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
    d.acos().to_degrees()
}

/// Inclination RMSE over the rows with moving = 1 and truth.
fn rmse_moving(samples: &[Sample], est: &[[f64; 3]]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (s, e) in samples.iter().zip(est) {
        if let (true, Some(up)) = (s.moving, s.up) {
            let a = angle_deg(*e, up);
            sum += a * a;
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

#[test]
fn independent_article_reproduces_the_published_rmse() {
    let Some(dir) = broad_dir() else {
        println!("SKIPPED: BROAD trials not found (../shared/data/broad or INCLINO_BROAD_DIR)");
        return;
    };
    let mut failures = Vec::new();
    for (prefix, expected) in PUBLISHED {
        let path = trial_path(&dir, prefix);
        let samples = read_broad(&path);
        let est = article_form_a(&samples, 10.0, 1.0 / 285.714, 0.01);
        let got = rmse_moving(&samples, &est);
        println!(
            "{}: independent f64 article RMSE moving = {got:.4} deg (published {expected:.3})",
            path.display()
        );
        if (got - expected).abs() > 0.002 {
            failures.push(format!("{prefix}: {got:.4} vs {expected:.3}"));
        }
    }
    assert!(failures.is_empty(), "mismatch: {failures:?}");
}

/// The library's f64 run of the same configuration, through the tool: must agree with the
/// published numbers to 0.01°, and with the independent implementation row by row (to 1e-8°).
#[test]
fn library_f64_matches_the_independent_implementation() {
    use inclino_study::study::{run_inclino, Precision, Variant};
    let Some(dir) = broad_dir() else {
        println!("SKIPPED: BROAD trials not found (../shared/data/broad or INCLINO_BROAD_DIR)");
        return;
    };
    let mut failures = Vec::new();
    for (prefix, expected) in PUBLISHED {
        let path = trial_path(&dir, prefix);
        let rec = inclino_study::data::read_file(&path, None).unwrap();
        let (stats, _) = run_inclino(&rec, Precision::F64, &Variant::article(), false).unwrap();
        let lib = stats.moving.rms();

        // Row by row against the independent implementation.
        let samples = read_broad(&path);
        let indep = article_form_a(&samples, 10.0, 1.0 / 285.714, 0.01);
        let config = Variant::article().config();
        let mut est = inclino::Estimator::<f64>::new(&config).unwrap();
        let dt = inclino::TimeStep::<f64>::from_seconds(rec.dt).unwrap();
        let mut worst: (f64, usize) = (0.0, 0);
        for (i, (row, ind)) in rec.rows.iter().zip(&indep).enumerate() {
            let out = est.update(row.acc, row.gyr, &dt);
            let d = inclino_study::metrics::angle_deg(out.rest, *ind);
            if d > worst.0 {
                worst = (d, i);
            }
        }
        println!(
            "{prefix}: library f64 RMSE moving = {lib:.4} deg (published {expected:.3}); \
             largest per-row angle to the independent run {:.3e} deg at row {}",
            worst.0, worst.1
        );
        if (lib - expected).abs() > 0.01 {
            failures.push(format!(
                "{prefix}: library {lib:.4} vs published {expected:.3}"
            ));
        }
        if worst.0 > 1e-8 {
            failures.push(format!(
                "{prefix}: row {} differs from the independent run by {:.3e} deg",
                worst.1, worst.0
            ));
        }
    }
    assert!(failures.is_empty(), "mismatch: {failures:?}");
}
