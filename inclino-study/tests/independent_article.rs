//! An independent f64 implementation of the article's estimator, written from the article's
//! description of the algorithm without the library or the tool's code, checked against the
//! inclination RMSEs published for the five shared BROAD trials.
//!
//! Needs the BROAD trials in `../shared/data/broad` (beside the repository) or in the directory
//! named by `INCLINO_BROAD_DIR`: the tests are ignored by default (`cargo test -- --ignored`
//! runs them where the trials are).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

/// The published numbers: trial file prefix and inclination RMSE over moving rows (°).
const PUBLISHED: [(&str, f64); 5] = [
    ("01_", 5.129),
    ("08_", 18.297),
    ("24_", 6.700),
    ("15_", 60.980),
    ("28_", 36.054),
];

/// One BROAD row: acc in m/s² (normalised below, so any unit does), gyro rad/s, truth up,
/// moving.
struct Sample {
    acc: [f64; 3],
    gyr: [f64; 3],
    up: Option<[f64; 3]>,
    moving: bool,
}

/// The shared reader (`inclino_data`, not the tool's conversion): the dataset's units as they are.
fn read_broad(path: &std::path::Path) -> Vec<Sample> {
    inclino_data::read_broad(path)
        .unwrap()
        .into_iter()
        .map(|r| Sample {
            acc: r.acc_ms2,
            gyr: r.gyr_rad_s,
            up: r.gt_up,
            moving: r.moving,
        })
        .collect()
}

/// The trial files with the published RMSE, or `None` when the shared trials are absent.
fn trials() -> Vec<(std::path::PathBuf, f64)> {
    let dir = inclino_data::find_broad_dir().expect("the shared BROAD trials");
    let paths = inclino_data::shared_trials(&dir).unwrap();
    paths
        .into_iter()
        .zip(PUBLISHED)
        .map(|(p, (prefix, e))| {
            assert!(p.file_name().unwrap().to_string_lossy().starts_with(prefix));
            (p, e)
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
#[ignore = "needs the shared BROAD trials (../shared/data/broad or INCLINO_BROAD_DIR); run with --ignored"]
fn independent_article_reproduces_the_published_rmse() {
    let mut failures = Vec::new();
    for (path, expected) in trials() {
        let prefix = path.file_name().unwrap().to_string_lossy().into_owned();
        let samples = read_broad(&path);
        let est = article_form_a(&samples, 10.0, inclino_data::BROAD_DT_S, 0.01);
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
#[ignore = "needs the shared BROAD trials (../shared/data/broad or INCLINO_BROAD_DIR); run with --ignored"]
fn library_f64_matches_the_independent_implementation() {
    use inclino_study::study::{run_inclino, Precision, Variant};
    let mut failures = Vec::new();
    for (path, expected) in trials() {
        let prefix = path.file_name().unwrap().to_string_lossy().into_owned();
        let rec = inclino_study::data::read_file(&path, None).unwrap();
        let (stats, _) = run_inclino(&rec, Precision::F64, &Variant::article(), false).unwrap();
        let lib = stats.moving.rms();

        // Row by row against the independent implementation.
        let samples = read_broad(&path);
        let indep = article_form_a(&samples, 10.0, inclino_data::BROAD_DT_S, 0.01);
        let mut worst: (f64, usize) = (0.0, 0);
        inclino_study::configs::run(
            &rec,
            Precision::F64,
            &Variant::article(),
            false,
            |i, step| {
                let d = inclino_study::metrics::angle_deg(step.rest, indep[i]);
                if d > worst.0 {
                    worst = (d, i);
                }
            },
        )
        .unwrap();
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
