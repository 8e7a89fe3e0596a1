//! Input handling: BROAD and generic CSV, empty ground-truth cells, malformed rows, units.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use inclino_data::{is_broad_header, BROAD_RATE_HZ, STANDARD_GRAVITY};
use inclino_study::data::{
    embedded, parse_csv, up_from_quaternion, AccUnit, AxisRemap, Format, GyrUnit, InputSpec,
    TruthColumns,
};

const HEADER: &str = "t_s,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,gt_qw,gt_qx,gt_qy,gt_qz,gt_up_x,gt_up_y,gt_up_z,moving";

fn broad(rows: &[&str]) -> String {
    let mut s = String::from(HEADER);
    for r in rows {
        s.push('\n');
        s.push_str(r);
    }
    s.push('\n');
    s
}

#[test]
fn broad_rows_with_empty_truth_cells() {
    let text = broad(&[
        "0.000000,0,0,9.80665,0.1,0,0,1,0,0,0,0,0,1,0",
        "0.003500,0,9.80665,0,0,0.2,0,,,,,,,,1",
        "0.007000,0,0,19.6133,0,0,0.3,1,0,0,0,0,0,2,1",
    ]);
    assert!(is_broad_header(HEADER));
    let r = parse_csv(&text, "x.csv", &Format::Broad).unwrap();
    assert_eq!(r.rows.len(), 3);
    assert_eq!(r.rows_with_truth(), 2);
    assert_eq!(r.moving_rows_with_truth(), 1);
    assert_eq!(r.rows[1].up, None);
    assert!(r.rows[1].moving && !r.rows[0].moving);
    // m/s² to g; the up vector is normalised.
    assert!((r.rows[0].acc[2] - 1.0).abs() < 1e-12);
    assert!((r.rows[2].acc[2] - 19.6133 / STANDARD_GRAVITY).abs() < 1e-12);
    assert_eq!(r.rows[2].up, Some([0.0, 0.0, 1.0]));
    assert_eq!(r.rows[1].gyr, [0.0, 0.2, 0.0]);
    assert!((r.dt - 1.0 / BROAD_RATE_HZ).abs() < 1e-15);
}

#[test]
fn malformed_rows_name_the_file_and_line() {
    let good = "0.000000,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0";
    // Line 1 is the header, so the third data row is line 4.
    let cases = [
        (
            "0.007000,0,0,9.8,0,0,0,1,0,0,0,0,0,1",
            "expected 15 cells, found 14",
        ),
        ("0.007000,0,zero,9.8,0,0,0,1,0,0,0,0,0,1,0", "\"acc_y\""),
        ("0.007000,0,0,9.8,0,0,0,1,0,0,0,0,,1,0", "partly empty"),
        ("0.007000,0,0,9.8,0,0,0,1,0,0,0,0,0,1,2", "\"moving\""),
        ("0.007000,0,0,9.8,0,0,0,1,0,0,0,0,0,0,1", "zero"),
    ];
    for (bad, what) in cases {
        let (second, last) = (
            good.replacen("0.000000", "0.003500", 1),
            good.replacen("0.000000", "9", 1),
        );
        let text = broad(&[good, &second, bad, &last]);
        let e = parse_csv(&text, "trial.csv", &Format::Broad).unwrap_err();
        assert_eq!(e.file, "trial.csv");
        assert_eq!(e.line, Some(4), "{e}");
        let shown = e.to_string();
        assert!(shown.starts_with("trial.csv:4: "), "{shown}");
        assert!(shown.contains(what), "{shown} should mention {what}");
    }
    // A header that is not BROAD's is reported on the header line.
    let e = parse_csv("t_s,acc_x\n0,1\n0,1\n", "h.csv", &Format::Broad).unwrap_err();
    assert_eq!(e.line, Some(1));
    assert!(
        e.to_string().starts_with("h.csv:1: not BROAD's header"),
        "{e}"
    );
}

#[test]
fn generic_csv_with_quaternion_counts_and_axis_map() {
    // Raw 16-bit counts at 2048 counts/g and 16.4 counts/(deg/s), sensor y = estimator x.
    let text = "time,ax,ay,az,wx,wy,wz,qw,qx,qy,qz\n\
                0.0,0,0,2048,0,0,0,1,0,0,0\n\
                0.01,0,1024,2048,164,0,0,,,,\n\
                0.02,0,0,2048,0,-328,0,0.9238795325,0.3826834324,0,0\n";
    let spec = InputSpec {
        time: "time".into(),
        acc: ["ax", "ay", "az"].map(String::from),
        gyr: ["wx", "wy", "wz"].map(String::from),
        truth: TruthColumns::Quaternion(["qw", "qx", "qy", "qz"].map(String::from)),
        moving: None,
        acc_unit: AccUnit::Counts {
            per_g: 2048.0,
            bits: 16,
        },
        gyr_unit: GyrUnit::Counts {
            per_dps: 16.4,
            bits: 16,
        },
        remap: AxisRemap::parse("y,-x,z").unwrap(),
        rate_hz: None,
    };
    let spec = Format::Generic(Box::new(spec));
    let r = parse_csv(text, "g.csv", &spec).unwrap();
    assert_eq!(r.rows.len(), 3);
    assert!((r.dt - 0.01).abs() < 1e-12, "dt from the median step");
    assert!(
        r.rows.iter().all(|x| x.moving),
        "no moving column: all rows count"
    );
    // acc (0, 0.5, 1) g in the sensor frame -> (0.5, -0, 1) after y,-x,z.
    let a = r.rows[1].acc;
    assert!((a[0] - 0.5).abs() < 1e-9 && a[1].abs() < 1e-12 && (a[2] - 1.0).abs() < 1e-9);
    // 164 counts = 10 deg/s on sensor x -> estimator -y.
    let g = r.rows[1].gyr;
    assert!(g[0].abs() < 1e-12 && (g[1] + 10f64.to_radians()).abs() < 1e-9);
    assert_eq!(r.rows[1].up, None);
    // 45° about x: up in the sensor frame = (0, sin 45°, cos 45°), then y,-x,z.
    let up = r.rows[2].up.unwrap();
    let h = 0.5f64.sqrt();
    assert!((up[0] - h).abs() < 1e-9 && up[1].abs() < 1e-12 && (up[2] - h).abs() < 1e-9);
    assert_eq!(up_from_quaternion(1.0, 0.0, 0.0, 0.0), [0.0, 0.0, 1.0]);
    // The raw counts are kept, so each precision converts them through inclino::units.
    let raw = r.raw.as_ref().unwrap();
    let (acc_counts, per_g, bits) = raw.acc.as_ref().unwrap();
    assert_eq!(
        (acc_counts[1], *per_g, *bits),
        ([0, 1024, 2048], 2048.0, 16)
    );
    assert_eq!(raw.gyr.as_ref().unwrap().0[2], [0, -328, 0]);
    let q = inclino_study::units::channel::<fixed::types::I16F16>(16, 2048.0, false).unwrap();
    assert_eq!(q.convert_clamped(1024), fixed::types::I16F16::from_num(0.5));

    // A count beyond 16 bits is an error naming the line.
    let bad = text.replace("0.02,0,0,2048", "0.02,0,0,40000");
    let e = parse_csv(&bad, "g.csv", &spec).unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    // A fractional count is not a count.
    let bad = text.replace("0.02,0,0,2048", "0.02,0,0,2048.5");
    assert_eq!(parse_csv(&bad, "g.csv", &spec).unwrap_err().line, Some(4));
}

#[test]
fn axis_map_parsing() {
    assert_eq!(AxisRemap::parse("x,y,z").unwrap(), AxisRemap::IDENTITY);
    let m = AxisRemap::parse("-y, x, +z").unwrap();
    assert_eq!(m.apply([1.0, 2.0, 3.0]), [-2.0, 1.0, 3.0]);
    assert!(AxisRemap::parse("x,x,z").is_err());
    assert!(AxisRemap::parse("x,y").is_err());
    assert!(AxisRemap::parse("x,y,w").is_err());
}

#[test]
fn the_embedded_excerpt_is_what_its_readme_says() {
    let r = embedded().unwrap();
    assert_eq!(r.rows.len(), 3500);
    assert_eq!(r.rows.len() - r.rows_with_truth(), 24);
    assert_eq!(r.rows.iter().filter(|x| x.moving).count(), 2858);
    assert!((r.rows[0].t - 26.25).abs() < 1e-9);
    let gmax = r
        .rows
        .iter()
        .flat_map(|x| x.gyr)
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!((gmax - 11.1643).abs() < 1e-4, "{gmax}");
}

#[test]
fn bad_input_is_an_error_not_a_silent_number() {
    let good = "0.000000,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1";
    let next = "0.003500,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1";
    // BROAD: a NaN or empty sensor cell, time going backwards or repeating: FILE:LINE.
    for (bad, what) in [
        (
            "0.007,0,0,NaN,0,0,0,1,0,0,0,0,0,1,1",
            "\"acc_z\": NaN is not a finite number",
        ),
        (
            "0.007,0,0,9.8,,0,0,1,0,0,0,0,0,1,1",
            "\"gyr_x\": empty cell",
        ),
        ("0.0035,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1", "repeats"),
        ("0.001,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1", "backwards"),
    ] {
        let e = parse_csv(&broad(&[good, next, bad]), "b.csv", &Format::Broad).unwrap_err();
        assert!(e.to_string().starts_with("b.csv:4: "), "{e}");
        assert!(e.to_string().contains(what), "{e} should say {what}");
    }
    // A recording without truth, or without truth while moving, cannot be studied.
    let no_truth = broad(&[
        "0.000000,0,0,9.8,0,0,0,,,,,,,,1",
        "0.003500,0,0,9.8,0,0,0,,,,,,,,1",
    ]);
    let e = parse_csv(&no_truth, "n.csv", &Format::Broad).unwrap_err();
    assert_eq!(e.line, None);
    assert!(
        e.to_string().starts_with("n.csv: no row has ground truth"),
        "{e}"
    );
    let at_rest = broad(&[
        good.replace(",1,1", ",1,0").as_str(),
        next.replace(",1,1", ",1,0").as_str(),
    ]);
    let e = parse_csv(&at_rest, "r.csv", &Format::Broad).unwrap_err();
    assert!(e.to_string().contains("no row in motion"), "{e}");

    // Generic CSV: the same checks through the column flags.
    let spec = Format::Generic(Box::new(InputSpec {
        time: "t".into(),
        acc: ["ax", "ay", "az"].map(String::from),
        gyr: ["gx", "gy", "gz"].map(String::from),
        truth: TruthColumns::Up(["ux", "uy", "uz"].map(String::from)),
        moving: None,
        acc_unit: AccUnit::G,
        gyr_unit: GyrUnit::RadPerSecond,
        remap: AxisRemap::IDENTITY,
        rate_hz: None,
    }));
    let head = "t,ax,ay,az,gx,gy,gz,ux,uy,uz\n0,0,0,1,0,0,0,0,0,1\n0.01,0,0,1,0,0,0,0,0,1\n";
    assert!(parse_csv(head, "g.csv", &spec).is_ok());
    for (bad, what) in [
        (
            "0.02,0,0,nan,0,0,0,0,0,1",
            "\"az\": \"nan\" is not a finite number",
        ),
        ("0.02,0,0,1,0,,0,0,0,1", "\"gy\": empty cell"),
        ("0.01,0,0,1,0,0,0,0,0,1", "repeats"),
        ("0.005,0,0,1,0,0,0,0,0,1", "backwards"),
        ("0.02,0,0,1,0,0,0,0,inf,1", "\"uy\""),
    ] {
        let e = parse_csv(&format!("{head}{bad}\n"), "g.csv", &spec).unwrap_err();
        assert!(e.to_string().starts_with("g.csv:4: "), "{e}");
        assert!(e.to_string().contains(what), "{e} should say {what}");
    }
    let e = parse_csv(
        "t,ax,ay,az,gx,gy,gz,ux,uy,uz\n0,0,0,1,0,0,0,,,\n0.01,0,0,1,0,0,0,,,\n",
        "g.csv",
        &spec,
    )
    .unwrap_err();
    assert!(e.to_string().contains("no row has ground truth"), "{e}");
}
