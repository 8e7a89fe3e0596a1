//! The command end to end: errors name the file and line and leave `--out` untouched; a good
//! run writes exactly the promised files.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

const HEADER: &str = "t_s,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,gt_qw,gt_qx,gt_qy,gt_qz,gt_up_x,gt_up_y,gt_up_z,moving";

fn tool() -> Command {
    Command::new(env!("CARGO_BIN_EXE_inclino-study"))
}

fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_malformed_row_names_file_and_line_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.csv");
    let row = "0.000000,0,0,9.8,0,0,0,1,0,0,0,0,0,1,0";
    std::fs::write(
        &bad,
        format!("{HEADER}\n{row}\n0.0035,0,0,nine,0,0,0,1,0,0,0,0,0,1,1\n{row}\n"),
    )
    .unwrap();
    // An --out directory that does not exist yet, and one that holds an older result.
    let fresh = tmp.path().join("fresh");
    let old = tmp.path().join("old");
    std::fs::create_dir(&old).unwrap();
    std::fs::write(old.join("results.csv"), "previous\n").unwrap();
    for out in [&fresh, &old] {
        let o = tool()
            .arg("--no-embedded")
            .arg("--data")
            .arg(&bad)
            .arg("--out")
            .arg(out)
            .arg("--report")
            .arg(tmp.path().join("REPORT.md"))
            .output()
            .unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        let want = format!("{}:3:", bad.display());
        assert!(err.contains(&want), "stderr {err:?} should name {want}");
        assert!(err.contains("acc_z"), "{err}");
    }
    assert!(!fresh.exists());
    assert_eq!(
        std::fs::read_to_string(old.join("results.csv")).unwrap(),
        "previous\n"
    );
    assert_eq!(entries(&old), ["results.csv"]);
    // No report, no temporary leftovers.
    assert_eq!(entries(tmp.path()), ["bad.csv", "old"]);
}

#[test]
fn the_default_run_writes_results_report_and_plots() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let report = tmp.path().join("ACCURACY.md");
    let o = tool()
        .args([
            "--no-shared",
            "--precisions",
            "f32,I16F16",
            "--threads",
            "2",
        ])
        .arg("--out")
        .arg(&out)
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("input used: 08_excerpt(embedded)"), "{err}");
    assert!(err.contains("input skipped: ../shared/data/broad"), "{err}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("Madgwick(ahrs)") && stdout.contains("I16F16"),
        "{stdout}"
    );

    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "trial,precision,form,options,rmse_moving_deg,max_moving_deg,rmse_all_deg,dev_vs_f64_rms_deg,dev_vs_f64_max_deg,fallback_steps"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 10));
    // f64 has no deviation from itself; the others do; peers have no fallback count.
    let f64_article = rows
        .iter()
        .find(|r| r[1] == "f64" && r[2] == "SinTan" && r[3] == "w=10 trap=off rz=0.01")
        .unwrap();
    assert!(f64_article[7].is_empty() && !f64_article[9].is_empty());
    assert!(f64_article[4].parse::<f64>().unwrap() > 0.0);
    let q = rows
        .iter()
        .find(|r| r[1] == "I16F16" && r[2] == "SinTan" && r[3] == "w=10 trap=off rz=0.01")
        .unwrap();
    assert!(q[7].parse::<f64>().unwrap() >= 0.0);
    let peer = rows.iter().find(|r| r[2] == "Madgwick(ahrs)").unwrap();
    assert!(peer[9].is_empty());

    let mut files = entries(&out);
    files.retain(|f| f.ends_with(".svg"));
    assert_eq!(
        files,
        [
            "deviation_vs_precision.svg",
            "error_over_time_08_excerpt_embedded_.svg",
            "error_vs_precision.svg",
            "wgyro_sweep.svg"
        ]
    );
    assert!(out.join("report.md").is_file());
    let md = std::fs::read_to_string(&report).unwrap();
    assert!(
        md.contains("](out/error_vs_precision.svg)"),
        "plots linked from the report"
    );
    assert!(md.contains("cargo run --release -p inclino-study -- --no-shared"));
    // Nothing but the results in the parent: no temporary files left.
    assert_eq!(entries(tmp.path()), ["ACCURACY.md", "out"]);
}

#[test]
fn generic_csv_with_raw_counts_quaternion_truth_and_cost_join() {
    let tmp = tempfile::tempdir().unwrap();
    // A sensor held still, tilted 30° about x: up = (0, sin 30°, cos 30°); truth as a
    // sensor-to-earth quaternion (cos 15°, sin 15°, 0, 0); accelerometer in raw counts at
    // 2048 counts/g, gyro at 16.4 counts/(deg/s) reading zero. Every fifth truth is missing.
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    let (qw, qx) = (15f64.to_radians().cos(), 15f64.to_radians().sin());
    let mut text = String::from("time,ax,ay,az,gx,gy,gz,qw,qx,qy,qz\n");
    for i in 0..400 {
        let truth = if i % 5 == 4 {
            ",,,".to_string()
        } else {
            format!("{qw},{qx},0,0")
        };
        text.push_str(&format!(
            "{},0,{},{},0,0,0,{truth}\n",
            i as f64 * 0.01,
            (2048.0 * s).round(),
            (2048.0 * c).round()
        ));
    }
    let data = tmp.path().join("still.csv");
    std::fs::write(&data, text).unwrap();
    let cost = tmp.path().join("cost.csv");
    std::fs::write(
        &cost,
        "chip,precision,mode,metric,per_step,flash_bytes,ram_bytes\n\
         cortex-m0,I16F16,article SinTan,cycles,1234,5678,90\n\
         cortex-m0,I16F16,prim: Scalar::atan2,cycles,99,,\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let o = tool()
        .args(["--no-embedded", "--precisions", "I16F16"])
        .arg("--data")
        .arg(&data)
        .args([
            "--time-col",
            "time",
            "--acc-cols",
            "ax,ay,az",
            "--gyr-cols",
            "gx,gy,gz",
        ])
        .args(["--quat-cols", "qw,qx,qy,qz"])
        .args(["--acc-unit", "counts:2048", "--gyr-unit", "counts:16.4"])
        .arg("--cost")
        .arg(&cost)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("input used: still — "), "{err}");
    assert!(
        err.contains("400 rows (320 with truth, 320 moving with truth)"),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    for l in csv.lines().skip(1) {
        let r: Vec<&str> = l.split(',').collect();
        if ["gyro-only", "accel-only", "SinTan", "CotSec"].contains(&r[2]) {
            // Rounding the counts to integers costs at most a few hundredths of a degree.
            let e: f64 = r[4].parse().unwrap();
            assert!(e < 0.05, "{l}");
        }
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("| cortex-m0 | I16F16 | article SinTan | cycles | 1,234 | 5,678 | 90 |"),
        "{md}"
    );

    // The choice per chip is the report's last section, with the one chip of this table.
    let last = md.rsplit("\n## ").next().unwrap();
    assert!(last.starts_with("Which precision on which chip"), "{last}");
    assert!(
        last.contains("| Cortex-M0 | **I16F16 article SinTan** | 1,234 cycles"),
        "{last}"
    );

    // A cost table named with --cost must exist; a malformed one is an error naming its line.
    for (name, text, want) in [
        ("absent.csv", None, "absent.csv: cannot read"),
        (
            "short.csv",
            Some("chip,precision,mode,metric,per_step,flash_bytes,ram_bytes\ncortex-m0,f32,rotation,cycles,12\n"),
            "short.csv:2: expected 7 cells, found 5",
        ),
        (
            "header.csv",
            Some("chip,cycles\ncortex-m0,12\n"),
            "header.csv:1: unexpected header",
        ),
    ] {
        let path = tmp.path().join(name);
        if let Some(t) = text {
            std::fs::write(&path, t).unwrap();
        }
        let o = tool()
            .args(["--no-embedded", "--precisions", "f32"])
            .arg("--data")
            .arg(&data)
            .args(["--time-col", "time", "--acc-cols", "ax,ay,az", "--gyr-cols", "gx,gy,gz"])
            .args(["--quat-cols", "qw,qx,qy,qz"])
            .args(["--acc-unit", "counts:2048", "--gyr-unit", "counts:16.4"])
            .arg("--cost")
            .arg(&path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("{}", tmp.path().join(want).display())), "{err} should say {want}");
    }
}

/// Runs the tool on one BROAD file and returns (exit code, stderr).
fn run_on(text: &str) -> (Option<i32>, String, String) {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("rec.csv");
    std::fs::write(&path, text).unwrap();
    let o = tool()
        .args(["--no-embedded", "--precisions", "f32", "--data"])
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).replace(&path.display().to_string(), "FILE");
    (
        o.status.code(),
        err,
        String::from_utf8_lossy(&o.stdout).into_owned(),
    )
}

#[test]
fn bad_input_exits_non_zero_naming_file_and_line() {
    let good = [
        "0.000000,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1",
        "0.003500,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1",
    ];
    let cases = [
        (
            "0.007,0,0,NaN,0,0,0,1,0,0,0,0,0,1,1",
            "FILE:4: column \"acc_z\": NaN is not a finite number",
        ),
        (
            "0.007,0,0,9.8,0,,0,1,0,0,0,0,0,1,1",
            "FILE:4: column \"gyr_y\": empty cell",
        ),
        (
            "0.0035,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1",
            "FILE:4: time 0.0035 s repeats",
        ),
        (
            "0.001,0,0,9.8,0,0,0,1,0,0,0,0,0,1,1",
            "FILE:4: time goes backwards",
        ),
    ];
    for (bad, want) in cases {
        let (code, err, out) = run_on(&format!("{HEADER}\n{}\n{}\n{bad}\n", good[0], good[1]));
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains(want), "{err:?} should say {want:?}");
        assert!(out.is_empty(), "nothing on stdout: {out}");
    }
    // A recording without ground truth stops the run too (it used to print "–" everywhere).
    let (code, err, _) = run_on(&format!(
        "{HEADER}\n0,0,0,9.8,0,0,0,,,,,,,,1\n0.0035,0,0,9.8,0,0,0,,,,,,,,1\n"
    ));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("FILE: no row has ground truth"), "{err}");
}

#[test]
fn version_and_help_succeed() {
    let o = tool().arg("--version").output().unwrap();
    assert!(o.status.success());
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        format!("inclino-study {}", env!("CARGO_PKG_VERSION"))
    );
    let o = tool().arg("--help").output().unwrap();
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for flag in [
        "--data",
        "--no-embedded",
        "--no-shared",
        "--out",
        "--report",
        "--precisions",
        "--threads",
        "--cost",
        "--full",
        "--format",
        "--time-col",
        "--acc-cols",
        "--gyr-cols",
        "--up-cols",
        "--quat-cols",
        "--moving-col",
        "--acc-unit",
        "--gyr-unit",
        "--count-bits",
        "--axis-map",
        "--rate",
    ] {
        assert!(help.contains(flag), "--help should list {flag}");
    }
    let o = tool().args(["--precisions", "f16"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
}
