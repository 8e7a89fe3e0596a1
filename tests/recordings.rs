//! Whole recordings: the rotation preset against its own f64 run in every Q
//! format, and the accuracy docs/BEYOND.md publishes. Runs on the BROAD excerpt
//! bundled in inclino-study/data/ and on the five trials in ../shared/data/broad,
//! each when present; a test whose data is absent (the excerpt is in a clone of
//! the workspace, not in the published package) prints that it is skipped.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{angle_deg, load_broad, rmse_moving, run, shared_broad, Row, BROAD_TRIALS as TRIALS};
use fixed::types::{I16F16, I6F10, I8F24};
use inclino::Config;

/// docs/BEYOND.md: `Config::rotation()` in f64, RMSE over motion per trial, degrees.
const PUBLISHED_F64: [f64; 5] = [0.532, 1.404, 0.619, 0.495, 1.098];
/// docs/BEYOND.md: deviation from the own f64 run over all five trials, RMS degrees
/// (published 0.00092, 0.00000, 0.06131; asserted rounded up at the first digit, the
/// I8F24 one at 0.00001).
const DEV_I16F16: f64 = 0.001;
const DEV_I8F24: f64 = 0.00001;
const DEV_I6F10: f64 = 0.07;

/// RMS over all rows of the angle between two runs, degrees (sum of squares, count).
fn dev(a: &[[f64; 3]], b: &[[f64; 3]]) -> (f64, usize) {
    (
        a.iter()
            .zip(b)
            .map(|(x, y)| angle_deg(*x, *y).powi(2))
            .sum(),
        a.len(),
    )
}

fn deviations(recordings: &[Vec<Row>]) -> [f64; 3] {
    let cfg = Config::rotation();
    let mut acc = [(0.0, 0usize); 3];
    for rows in recordings {
        let reference = run::<f64>(rows, &cfg);
        for (k, d) in [
            dev(&run::<I16F16>(rows, &cfg), &reference),
            dev(&run::<I8F24>(rows, &cfg), &reference),
            dev(&run::<I6F10>(rows, &cfg), &reference),
        ]
        .into_iter()
        .enumerate()
        {
            acc[k].0 += d.0;
            acc[k].1 += d.1;
        }
    }
    acc.map(|(s, n)| (s / n as f64).sqrt())
}

#[test]
fn bundled_excerpt_rotation_mode_tracks_its_f64_run() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("inclino-study/data/broad_08_excerpt.csv");
    if !path.exists() {
        println!("skipped: inclino-study/data/broad_08_excerpt.csv is not in this package (it is in a clone of the workspace): nothing checked");
        return;
    }
    let rows = load_broad(&path);
    assert!(rows.len() > 1000);
    let [i16f16, i8f24, i6f10] = deviations(std::slice::from_ref(&rows));
    println!("excerpt: deviation from f64, RMS deg: I16F16 {i16f16:.5}, I8F24 {i8f24:.6}, I6F10 {i6f10:.4}");
    assert!(i16f16 <= DEV_I16F16 && i8f24 <= DEV_I8F24 && i6f10 <= DEV_I6F10);
    // The rotation preset beats the article's method on this stretch of fast rotations.
    let article = rmse_moving(&rows, &run::<f64>(&rows, &Config::default()));
    let rotation = rmse_moving(&rows, &run::<f64>(&rows, &Config::rotation()));
    println!("excerpt: RMSE over motion, deg: article {article:.3}, rotation {rotation:.3}");
    assert!(rotation < article / 3.0);
}

#[test]
fn broad_trials_match_the_published_accuracy() {
    let Some(recordings) = shared_broad(&TRIALS) else {
        return;
    };
    for (k, rows) in recordings.iter().enumerate() {
        let e = rmse_moving(rows, &run::<f64>(rows, &Config::rotation()));
        println!(
            "{}: rotation preset RMSE over motion {e:.3} deg",
            &TRIALS[k][..2]
        );
        assert!(
            (e - PUBLISHED_F64[k]).abs() <= 0.0005,
            "{}: {e} vs published {}",
            TRIALS[k],
            PUBLISHED_F64[k]
        );
    }
    let [i16f16, i8f24, i6f10] = deviations(&recordings);
    println!("five trials: deviation from f64, RMS deg: I16F16 {i16f16:.5}, I8F24 {i8f24:.6}, I6F10 {i6f10:.4}");
    assert!(i16f16 <= DEV_I16F16, "I16F16 {i16f16}");
    assert!(i8f24 <= DEV_I8F24, "I8F24 {i8f24}");
    assert!(i6f10 <= DEV_I6F10, "I6F10 {i6f10}");
}
