//! The choice per chip on hand-made candidates, the committed cost figures, and the aligned
//! stdout table.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use inclino_study::cost::{self, choose, method_of, tolerance, Candidate};
use inclino_study::report::{text_table, thousands, Align};

fn cand(precision: &str, per_step: f64, rmse_deg: f64) -> Candidate {
    Candidate {
        precision: precision.into(),
        mode: "Config::rotation()".into(),
        per_step,
        flash_bytes: None,
        stand_in: None,
        rmse_deg,
    }
}

#[test]
fn the_cheapest_within_the_tolerance_of_the_best_is_chosen() {
    // Best 1.00°: the tolerance is 0.05° (5 % of 1.00° is 0.05° too).
    assert_eq!(tolerance(1.0), 0.05);
    assert_eq!(tolerance(10.0), 0.5);
    let c = choose(
        "chip",
        "cycles",
        vec![
            cand("f64", 80_000.0, 1.00),
            cand("f32", 29_000.0, 1.00),
            cand("I16F16", 12_000.0, 1.04),
            cand("I6F10", 4_000.0, 1.06),
            cand("I4F12", 3_900.0, f64::NAN),
        ],
    )
    .unwrap();
    assert_eq!(c.best.precision, "f32", "as accurate as f64, and cheaper");
    assert_eq!(c.pick.precision, "I16F16", "I6F10 is 0.06° worse: outside");
    assert_eq!(c.candidates, (4, 3), "the NaN candidate does not count");
    // Equal cost: the more accurate one.
    let c = choose(
        "chip",
        "cycles",
        vec![
            cand("a", 10.0, 2.0),
            cand("b", 10.0, 1.99),
            cand("c", 11.0, 1.98),
        ],
    )
    .unwrap();
    assert_eq!(c.pick.precision, "b");
    assert!(choose("chip", "cycles", vec![cand("x", 1.0, f64::NAN)]).is_none());
}

#[test]
fn the_committed_figures_name_their_commit_and_join_by_mode_name() {
    let t = cost::committed("target/cost/cost.csv").unwrap();
    match &t.source {
        cost::CostSource::Committed { provenance, .. } => {
            assert!(provenance.contains("measured at commit "), "{provenance}")
        }
        other => panic!("{other:?}"),
    }
    // The figures the report quotes: f32 with avr-libc against I16F16 on the AVR.
    let avr = |p: &str| {
        t.rows
            .iter()
            .find(|r| {
                r.chip.starts_with("atmega") && r.precision == p && r.mode == "Config::rotation()"
            })
            .map(|r| r.per_step.round())
    };
    // The same figures as the committed file's own lines for them (read here as text).
    let line = |p: &str| {
        cost::COMMITTED
            .lines()
            .find_map(|l| l.strip_prefix(&format!("atmega328p,{p},Config::rotation(),cycles,")))
            .and_then(|rest| rest.split(',').next())
            .map(|v| v.parse::<f64>().unwrap().round())
    };
    assert!(line("f32+avr-libc").is_some() && line("I16F16").is_some());
    assert_eq!(avr("f32+avr-libc"), line("f32+avr-libc"));
    assert_eq!(avr("I16F16"), line("I16F16"));
    // Every step row of the table names a mode the study runs (the timer-fed variants are
    // the harness's own: the same estimator with another time step).
    for r in t
        .rows
        .iter()
        .filter(|r| !r.mode.starts_with("prim: ") && !r.mode.ends_with(" + TickClock"))
    {
        assert!(method_of(r).is_some(), "{r:?}");
    }
}

#[test]
fn the_text_table_stays_aligned_for_long_labels() {
    let rows = vec![
        vec!["a".to_string(), "1.5".to_string()],
        vec![
            "tau=2s trap=off bias=on lpf2=1.5s (Config::rotation())".to_string(),
            "12.25".to_string(),
        ],
    ];
    let t = text_table(
        &["options", "RMSE (°)"],
        &[Align::Left, Align::Right],
        &rows,
    );
    let lines: Vec<&str> = t.lines().collect();
    let ends: Vec<usize> = lines.iter().map(|l| l.chars().count()).collect();
    assert_eq!(ends, [ends[0]; 3], "{t}");
    assert!(
        lines[1].ends_with("     1.5") && lines[2].ends_with("12.25"),
        "{t}"
    );
    assert_eq!(thousands(1234567.4), "1,234,567");
    assert_eq!(thousands(999.0), "999");
}
