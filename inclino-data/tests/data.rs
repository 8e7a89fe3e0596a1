//! The reader on good and bad BROAD text, the generator against 128-bit arithmetic, and the
//! shared trials when they are present.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use inclino_data::{
    find_broad_dir, finite_cell, is_broad_header, parse_broad, read_broad, shared_trials, Lcg,
    TimeOrder, BROAD_HEADER, BROAD_RATE_HZ, BROAD_TRIALS, STANDARD_GRAVITY,
};

fn broad(rows: &[&str]) -> String {
    let mut s = BROAD_HEADER.join(",");
    for r in rows {
        s.push('\n');
        s.push_str(r);
    }
    s.push('\n');
    s
}

const GOOD: [&str; 3] = [
    "0.000000,0,0,9.80665,0.1,0,0,1,0,0,0,0,0,1,0",
    "0.003500,0,9.80665,0,0,0.2,0,,,,,,,,1",
    "0.007000,1,2,3,4,5,6,0.5,0.5,0.5,0.5,0,1,0,1",
];

#[test]
fn good_rows_are_read_in_the_dataset_units() {
    let rows = parse_broad(&broad(&GOOD), "t.csv").unwrap();
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0].acc_g(), [0.0, 0.0, 1.0]);
    assert_eq!(rows[0].gyr_rad_s, [0.1, 0.0, 0.0]);
    assert_eq!(rows[0].gt_up, Some([0.0, 0.0, 1.0]));
    assert!(!rows[0].moving && rows[1].moving);
    assert_eq!((rows[1].gt_up, rows[1].gt_quat), (None, None));
    assert_eq!(rows[2].gt_quat, Some([0.5; 4]));
    assert_eq!(rows[2].acc_ms2, [1.0, 2.0, 3.0]);
    assert_eq!(rows[2].t_s, 0.007);
    assert!(is_broad_header(&BROAD_HEADER.join(",")));
    assert!(!is_broad_header("t_s,acc_x"));
}

#[test]
fn every_bad_row_names_file_line_and_what() {
    // The bad row is the third data row: line 4 (the header is line 1).
    let cases = [
        (
            "0.007,0,0,9.8,0,0,0,1,0,0,0,0,0,1",
            "expected 15 cells, found 14",
        ),
        ("0.007,0,zero,9.8,0,0,0,1,0,0,0,0,0,1,0", "\"acc_y\""),
        (
            "0.007,0,0,,0,0,0,1,0,0,0,0,0,1,0",
            "column \"acc_z\": empty cell",
        ),
        (
            "0.007,0,0,9.8,NaN,0,0,1,0,0,0,0,0,1,0",
            "\"gyr_x\": NaN is not a finite",
        ),
        (
            "0.007,0,0,9.8,0,inf,0,1,0,0,0,0,0,1,0",
            "\"gyr_y\": inf is not a finite",
        ),
        ("0.007,0,0,9.8,0,0,0,1,0,0,0,0,,1,0", "partly empty"),
        ("0.007,0,0,9.8,0,0,0,1,0,0,0,0,0,1,2", "\"moving\""),
        ("0.0035,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0", "repeats"),
        ("0.001,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0", "backwards"),
        (",0,0,9.8,0,0,0,1,0,0,0,0,0,1,0", "\"t_s\": empty cell"),
    ];
    let good = [
        "0.000,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0",
        "0.0035,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0",
    ];
    for (bad, what) in cases {
        let text = broad(&[good[0], good[1], bad, "9,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0"]);
        let e = parse_broad(&text, "trial.csv").unwrap_err();
        assert_eq!((e.file.as_str(), e.line), ("trial.csv", Some(4)), "{e}");
        let shown = e.to_string();
        assert!(shown.starts_with("trial.csv:4: "), "{shown}");
        assert!(shown.contains(what), "{shown:?} should say {what:?}");
    }
    let e = parse_broad("t_s,acc_x\n0,1\n", "h.csv").unwrap_err();
    assert_eq!(e.line, Some(1));
    assert!(e.to_string().contains("not BROAD's header"), "{e}");
    let e = read_broad(std::path::Path::new("no/such.csv")).unwrap_err();
    assert!(e.to_string().starts_with("no/such.csv: cannot read"), "{e}");
}

#[test]
fn the_sensor_reader_takes_an_excerpt_without_truth_and_checks_it_alike() {
    use inclino_data::read_sensors_from;
    let text = "t_s,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,moving\n\
                0.0,0,0,9.80665,0.1,0.2,0.3,1\n0.0035,1,2,3,4,5,6,0\n";
    let rows = read_sensors_from(text.as_bytes(), "m.csv").unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0].acc_g(), [0.0, 0.0, 1.0]);
    assert_eq!(rows[1].gyr_rad_s, [4.0, 5.0, 6.0]);
    // Full BROAD rows read too (the ground truth is ignored).
    let full = read_sensors_from(broad(&GOOD).as_bytes(), "f.csv").unwrap();
    assert_eq!(full[2].acc_ms2, [1.0, 2.0, 3.0]);
    let e = read_sensors_from(
        format!("{text}0.0035,1,2,NaN,4,5,6,0\n").as_bytes(),
        "m.csv",
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("m.csv:4: "), "{e}");
    let e = read_sensors_from("t_s,acc_x\n0,1\n".as_bytes(), "h.csv").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("h.csv:1: header has no column \"acc_y\""),
        "{e}"
    );
}

#[test]
fn helpers_reject_what_is_not_a_number_or_not_in_order() {
    assert_eq!(finite_cell(" 1.5 ", "a"), Ok(1.5));
    for bad in ["", "NaN", "-inf", "x"] {
        assert!(
            finite_cell(bad, "a").unwrap_err().contains("\"a\""),
            "{bad}"
        );
    }
    let mut o = TimeOrder::default();
    assert!(o.push(0.0).is_ok() && o.push(0.1).is_ok());
    assert!(o.push(0.1).unwrap_err().contains("repeats"));
    assert!(o.push(0.05).unwrap_err().contains("backwards"));
}

#[test]
fn the_generator_is_the_mmix_lcg() {
    let mut g = Lcg::new(12345);
    let mut s: u128 = 12345;
    for _ in 0..1000 {
        s = (s * Lcg::MULTIPLIER as u128 + Lcg::INCREMENT as u128) % (1u128 << 64);
        assert_eq!(g.next_u64() as u128, s);
    }
    let mut a = Lcg::new(7);
    let mut b = Lcg::new(7);
    for _ in 0..1000 {
        let x = b.next_u64();
        let u = a.uniform(-2.0, 3.0);
        assert_eq!(u, -2.0 + 5.0 * ((x >> 11) as f64 / (1u64 << 53) as f64));
        assert!((-2.0..3.0).contains(&u));
        assert_eq!(a.next_u32(), (b.next_u64() >> 32) as u32);
        let v = a.signed_unit();
        assert_eq!(
            v,
            ((b.next_u64() >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        );
    }
}

#[test]
fn the_facts_are_the_datasets() {
    assert_eq!(BROAD_RATE_HZ, 285.714);
    assert_eq!(STANDARD_GRAVITY, 9.80665);
    assert_eq!(inclino_data::BROAD_DT_S, 1.0 / 285.714);
}

#[test]
#[ignore = "needs the shared BROAD trials (shared/data/broad beside the workspace, or INCLINO_BROAD_DIR): run with --ignored where they are"]
fn the_shared_trials_read_without_error() {
    let dir = find_broad_dir().expect("shared BROAD trials");
    for (path, name) in shared_trials(&dir).unwrap().iter().zip(BROAD_TRIALS) {
        let rows = read_broad(path).unwrap();
        assert!(rows.len() > 50_000, "{name}: {} rows", rows.len());
        // Every time step is one sample period (the file's t_s has six decimals: 0.003500 s,
        // against 1 / 285.714 Hz = 0.0035000035 s).
        for w in rows.windows(2) {
            let step = w[1].t_s - w[0].t_s;
            assert!(
                (step - inclino_data::BROAD_DT_S).abs() < 1e-8,
                "{name}: step {step}"
            );
        }
        assert!(
            rows.iter()
                .filter(|r| r.moving && r.gt_up.is_some())
                .count()
                > 30_000
        );
    }
}
