//! Established filters on the scenario suite: the RMS tilt error of each, in degrees.
//!
//! Filters, each with its crate's defaults, IMU (gyroscope + accelerometer) only:
//! - Madgwick (`ahrs` 0.8, `update_imu`, β = 0.1), started from the first accelerometer sample;
//! - Mahony (`ahrs` 0.8, `update_imu`, kp = 0.5, ki = 0), started likewise;
//! - VQF (`vqf` 0.4.1, a third-party Rust port of Laidig & Seel's filter without the
//!   magnetometer step, `VqfParameters::default()`: motion and rest bias estimation on), in
//!   f32 as the crate computes, fed m/s² and rad/s from the first sample on. This port departs
//!   from the authors' reference implementation in three places, so its figures are the
//!   port's, not VQF's: the gyroscope step integrates the raw rate, not the rate minus the
//!   estimated bias (the bias is estimated but never removed); the rest detector compares the
//!   gyroscope deviation in rad/s with the threshold in °/s (2 rad/s instead of 2 °/s); the
//!   vertical component of the motion bias error is set to 0 instead of −(R b)_z.
//!
//! The estimated "up" is earth z seen in the sensor frame, the third row of the rotation
//! matrix of the estimated sensor-to-earth quaternion. The tilt error of a sample is the angle
//! between the estimated and the true up vectors; the table gives its RMS over the samples
//! where the device moves and over all samples.
//!
//! Run: `cargo run --release -p inclino-sim --features peers --example peers [-- BROAD.csv ...]`.
//! Each CSV file given in BROAD's layout (`t_s, acc_x..z` in m/s², `gyr_x..z` in rad/s,
//! `gt_qw..gt_qz`, `gt_up_x..z`, `moving`) is run too, with its `moving` column and its
//! `gt_up` truth (rows without truth are fed to the filters but not scored), at the rate given
//! by its `t_s` column.

use std::error::Error;
use std::time::Duration;

use ahrs::{Ahrs, Madgwick, Mahony};
use inclino_sim::trajectory::up_from_quat;
use inclino_sim::STANDARD_GRAVITY;
use nalgebra::{UnitQuaternion, Vector3};
use vqf::{Vqf, VqfParameters};

/// One input run: readings, truth, and which samples count as moving.
struct Run {
    name: String,
    rate_hz: f64,
    acc_g: Vec<[f64; 3]>,
    gyr_rad_s: Vec<[f64; 3]>,
    up_truth: Vec<Option<[f64; 3]>>,
    moving: Vec<bool>,
}

#[derive(Clone, Copy, Debug)]
enum Peer {
    Madgwick,
    Mahony,
    Vqf,
}

const PEERS: [Peer; 3] = [Peer::Madgwick, Peer::Mahony, Peer::Vqf];

impl Peer {
    fn name(self) -> &'static str {
        match self {
            Peer::Madgwick => "Madgwick b=0.1",
            Peer::Mahony => "Mahony kp=0.5",
            Peer::Vqf => "vqf 0.4.1 dflt",
        }
    }
}

fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| v.map(|c| c / n))
}

/// Angle between two directions (degrees), robust near 0 and 180°.
fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let c = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    c.atan2(d).to_degrees()
}

/// The sensor-to-earth quaternion that turns the measured up `a` onto earth z.
fn initial_quaternion(a: [f64; 3]) -> UnitQuaternion<f64> {
    let v = Vector3::new(a[0], a[1], a[2]);
    UnitQuaternion::rotation_between(&v, &Vector3::z()).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn up_f64(q: &UnitQuaternion<f64>) -> [f64; 3] {
    up_from_quat([q.w, q.i, q.j, q.k])
}

fn up_f32(q: &nalgebra_vqf::UnitQuaternion<f32>) -> [f64; 3] {
    up_from_quat([q.w, q.i, q.j, q.k].map(f64::from))
}

/// Runs `peer` over `run`; returns the estimated up after each sample.
fn estimate(peer: Peer, run: &Run) -> Vec<[f64; 3]> {
    let dt = 1.0 / run.rate_hz;
    let n = run.acc_g.len();
    let mut out = Vec::with_capacity(n);
    let first = run
        .acc_g
        .first()
        .and_then(|&a| unit(a))
        .unwrap_or([0.0, 0.0, 1.0]);
    match peer {
        Peer::Madgwick | Peer::Mahony => {
            let q0 = initial_quaternion(first);
            let mut mad = Madgwick::new_with_quat(dt, 0.1, q0);
            let mut mah = Mahony::new_with_quat(dt, 0.5, 0.0, q0);
            out.push(up_f64(&q0));
            for k in 1..n {
                let g = Vector3::from(run.gyr_rad_s[k]);
                let a = Vector3::from(run.acc_g[k]);
                let q = match peer {
                    Peer::Madgwick => {
                        // A zero accelerometer makes update_imu fail before its gyro step.
                        if mad.update_imu(&g, &a).is_err() {
                            let _ = mad.update_gyro(&g);
                        }
                        mad.quat
                    }
                    _ => {
                        if mah.update_imu(&g, &a).is_err() {
                            let _ = mah.update_gyro(&g);
                        }
                        mah.quat
                    }
                };
                out.push(up_f64(&q));
            }
        }
        Peer::Vqf => {
            let period = Duration::from_secs_f64(dt);
            let mut f = Vqf::new(period, period, VqfParameters::default());
            for k in 0..n {
                let g = run.gyr_rad_s[k].map(|c| c as f32);
                let a = run.acc_g[k].map(|c| (c * STANDARD_GRAVITY) as f32);
                f.update(
                    nalgebra_vqf::Vector3::from(g),
                    nalgebra_vqf::Vector3::from(a),
                );
                out.push(up_f32(&f.orientation()));
            }
        }
    }
    out
}

/// RMS tilt error (degrees) over the moving samples and over all samples with truth, and the
/// number of each.
fn rmse(run: &Run, est: &[[f64; 3]]) -> (f64, usize, f64, usize) {
    let (mut s_mov, mut n_mov, mut s_all, mut n_all) = (0.0, 0, 0.0, 0);
    for (k, e) in est.iter().enumerate() {
        let Some(t) = run.up_truth[k] else { continue };
        let err = angle_deg(*e, t);
        s_all += err * err;
        n_all += 1;
        if run.moving[k] {
            s_mov += err * err;
            n_mov += 1;
        }
    }
    let r = |s: f64, n: usize| {
        if n == 0 {
            f64::NAN
        } else {
            (s / n as f64).sqrt()
        }
    };
    (r(s_mov, n_mov), n_mov, r(s_all, n_all), n_all)
}

fn from_recording(rec: &inclino_sim::Recording) -> Run {
    Run {
        name: rec.name.clone(),
        rate_hz: rec.rate_hz,
        acc_g: rec.acc_g.clone(),
        gyr_rad_s: rec.gyr_rad_s.clone(),
        up_truth: rec.up_truth.iter().map(|&u| Some(u)).collect(),
        moving: rec.moving.clone(),
    }
}

fn parse_broad(path: &str) -> Result<Run, Box<dyn Error>> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut lines = text.lines();
    let header = lines.next().ok_or_else(|| format!("{path}: empty file"))?;
    if header.trim() != inclino_sim::BROAD_COLUMNS.join(",") {
        return Err(format!("{path}: not BROAD's column layout: {header}").into());
    }
    let mut run = Run {
        name: std::path::Path::new(path)
            .file_stem()
            .map_or_else(|| path.to_string(), |s| s.to_string_lossy().into_owned()),
        rate_hz: 0.0,
        acc_g: Vec::new(),
        gyr_rad_s: Vec::new(),
        up_truth: Vec::new(),
        moving: Vec::new(),
    };
    let mut t = Vec::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 15 {
            return Err(format!("{path}:{}: {} cells, expected 15", i + 2, cells.len()).into());
        }
        let num = |j: usize| -> Result<f64, Box<dyn Error>> {
            cells[j]
                .parse::<f64>()
                .map_err(|e| format!("{path}:{}: column {j}: {e}", i + 2).into())
        };
        t.push(num(0)?);
        run.acc_g
            .push([num(1)?, num(2)?, num(3)?].map(|c| c / STANDARD_GRAVITY));
        run.gyr_rad_s.push([num(4)?, num(5)?, num(6)?]);
        run.up_truth.push(if cells[11].is_empty() {
            None
        } else {
            unit([num(11)?, num(12)?, num(13)?])
        });
        run.moving.push(num(14)? == 1.0);
    }
    if t.len() < 2 {
        return Err(format!("{path}: fewer than two rows").into());
    }
    run.rate_hz = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
    Ok(run)
}

fn print_table(runs: &[Run], moving_note: &str) -> Vec<[f64; 3]> {
    println!(
        "{:<44} {:>9} {:>7} {:>7} | {:>16} {:>16} {:>16}",
        "input",
        "rate_Hz",
        "moving",
        "all",
        PEERS[0].name(),
        PEERS[1].name(),
        PEERS[2].name()
    );
    println!(
        "{:<44} {:>9} {:>7} {:>7} | {:>16} {:>16} {:>16}",
        "", "", "samples", "samples", "mov / all (deg)", "mov / all (deg)", "mov / all (deg)"
    );
    let mut moving_rmse = Vec::new();
    for run in runs {
        let mut cells = Vec::new();
        let mut row = [f64::NAN; 3];
        let mut counts = (0, 0);
        for (p, peer) in PEERS.iter().enumerate() {
            let est = estimate(*peer, run);
            let (m, nm, a, na) = rmse(run, &est);
            counts = (nm, na);
            row[p] = m;
            cells.push(format!("{m:>7.3} / {a:>6.3}"));
        }
        moving_rmse.push(row);
        println!(
            "{:<44} {:>9.3} {:>7} {:>7} | {:>16} {:>16} {:>16}",
            run.name, run.rate_hz, counts.0, counts.1, cells[0], cells[1], cells[2]
        );
    }
    println!("moving: {moving_note}");
    moving_rmse
}

fn main() -> Result<(), Box<dyn Error>> {
    println!("RMS tilt error (deg): angle between estimated and true up");
    println!();
    let runs: Vec<Run> = inclino_sim::scenarios::all()
        .iter()
        .map(|s| from_recording(&s.generate()))
        .collect();
    print_table(
        &runs,
        "true body rate above 0.005 rad/s or true linear acceleration above 0.005 g",
    );

    let files: Vec<String> = std::env::args().skip(1).collect();
    if !files.is_empty() {
        println!();
        let broad = files
            .iter()
            .map(|f| parse_broad(f))
            .collect::<Result<Vec<_>, _>>()?;
        let rows = print_table(
            &broad,
            "the file's moving column (1 in BROAD's motion phases); rows without truth not scored",
        );
        let n = rows.len() as f64;
        let mean: Vec<String> = (0..3)
            .map(|p| {
                format!(
                    "{}: {:.3}",
                    PEERS[p].name(),
                    rows.iter().map(|r| r[p]).sum::<f64>() / n
                )
            })
            .collect();
        println!(
            "mean over the {} files of the moving RMSE (deg): {}",
            rows.len(),
            mean.join(", ")
        );
    }
    Ok(())
}
