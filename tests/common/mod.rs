//! Shared test helpers: the article's algorithm evaluated literally in f64.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(dead_code)]

use inclino::Form;

/// One step of the article, literally (tan, cot and sec as written), in f64.
/// `rates = [RateAxz, RateAyz]` in rad/s. Returns `(Rgyro or None on fallback, Rest(n))`.
pub fn literal_step(
    rest: [f64; 3],
    acc: [f64; 3],
    rates: [f64; 2],
    dt: f64,
    w_gyro: f64,
    thr: f64,
    form: Form,
) -> (Option<[f64; 3]>, [f64; 3]) {
    let rgyro = literal_rgyro(rest, rates, dt, thr, form);
    let g = rgyro.unwrap_or(rest);
    let n = norm(acc);
    let a = [acc[0] / n, acc[1] / n, acc[2] / n];
    let b = [0, 1, 2].map(|i| (a[i] + g[i] * w_gyro) / (1.0 + w_gyro));
    let m = norm(b);
    (rgyro, b.map(|c| c / m))
}

/// Steps 1-4 of the article, literally.
pub fn literal_rgyro(
    rest: [f64; 3],
    rates: [f64; 2],
    dt: f64,
    thr: f64,
    form: Form,
) -> Option<[f64; 3]> {
    let [rx, ry, rz] = rest;
    if rz.abs() < thr {
        return None;
    }
    let axz = rx.atan2(rz) + rates[0] * dt;
    let ayz = ry.atan2(rz) + rates[1] * dt;
    if axz.cos().abs() < thr || ayz.cos().abs() < thr {
        return None;
    }
    let (gx, gy) = match form {
        Form::SinTan => (
            axz.sin() / (1.0 + axz.cos().powi(2) * ayz.tan().powi(2)).sqrt(),
            ayz.sin() / (1.0 + ayz.cos().powi(2) * axz.tan().powi(2)).sqrt(),
        ),
        Form::CotSec => {
            let cot = |a: f64| 1.0 / a.tan();
            let sec = |a: f64| 1.0 / a.cos();
            let sign = |a: f64| if a.sin() < 0.0 { -1.0 } else { 1.0 };
            (
                sign(axz) / (1.0 + cot(axz).powi(2) * sec(ayz).powi(2)).sqrt(),
                sign(ayz) / (1.0 + cot(ayz).powi(2) * sec(axz).powi(2)).sqrt(),
            )
        }
    };
    let gz = rz.signum() * (1.0 - gx * gx - gy * gy).max(0.0).sqrt();
    Some([gx, gy, gz])
}

pub fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Angle between two vectors, degrees.
pub fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    norm(c).atan2(d).to_degrees()
}

/// Unit vector from polar angles: tilt from +z, azimuth about z (radians).
pub fn unit(tilt: f64, azimuth: f64) -> [f64; 3] {
    [
        tilt.sin() * azimuth.cos(),
        tilt.sin() * azimuth.sin(),
        tilt.cos(),
    ]
}

#[allow(unused_imports)] // each test file uses some of them
pub use inclino_data::{BROAD_RATE_HZ, BROAD_TRIALS};

/// The estimates of one run over a recording, as f64 unit vectors.
pub fn run<T: inclino::Scalar>(rows: &[Row], cfg: &inclino::Config) -> Vec<[f64; 3]> {
    let mut est = cfg.build::<T>().unwrap();
    let dt = inclino::TimeStep::<T>::from_seconds(1.0 / BROAD_RATE_HZ).unwrap();
    rows.iter()
        .map(|r| {
            est.update(r.acc_g.map(T::from_f64), r.gyr.map(T::from_f64), dt)
                .rest
                .map(T::to_f64)
        })
        .collect()
}

/// Inclination RMSE over the moving rows with truth, degrees (BROAD's metric).
pub fn rmse_moving(rows: &[Row], est: &[[f64; 3]]) -> f64 {
    let e: Vec<f64> = rows
        .iter()
        .zip(est)
        .filter_map(|(r, e)| {
            r.up.filter(|_| r.moving)
                .map(|up| angle_deg(*e, up).powi(2))
        })
        .collect();
    (e.iter().sum::<f64>() / e.len().max(1) as f64).sqrt()
}

/// One row of a BROAD CSV: accelerometer in g, gyro in rad/s, truth "up", moving.
pub struct Row {
    pub acc_g: [f64; 3],
    pub gyr: [f64; 3],
    pub up: Option<[f64; 3]>,
    pub moving: bool,
}

/// Reads a BROAD CSV through `inclino-data` (columns and units: ../shared/data/README.md).
pub fn load_broad(path: &std::path::Path) -> Vec<Row> {
    inclino_data::read_broad(path)
        .unwrap()
        .into_iter()
        .map(|r| Row {
            acc_g: r.acc_g(),
            gyr: r.gyr_rad_s,
            up: r.gt_up,
            moving: r.moving,
        })
        .collect()
}

/// The BROAD trials in ../shared/data/broad, or `None` (and a note) when absent.
pub fn shared_broad(names: &[&str]) -> Option<Vec<Vec<Row>>> {
    let Some(dir) = inclino_data::find_broad_dir() else {
        println!("skipped: ../shared/data/broad is not here (a user's clone): the five-trial checks do not run");
        return None;
    };
    Some(names.iter().map(|n| load_broad(&dir.join(n))).collect())
}

/// The coefficient a time step hands the estimator (what `Article::rgyro` takes), read
/// through the public API: the step coefficients after one update of a throwaway estimator.
pub fn coef_of<T: inclino::Scalar>(dt: inclino::TimeStep<T>) -> inclino::Coef<T> {
    let mut est = inclino::presets::article::<T>().unwrap();
    est.update([T::ZERO; 3], [T::ZERO; 3], dt);
    est.step_coefs().dt
}

/// The article mode of a run-time estimator (panics for the rotation mode).
pub fn article_mode<T: inclino::Scalar>(est: &inclino::DynEstimator<T>) -> &inclino::Article<T> {
    match est.mode() {
        inclino::AnyMode::Article(a) => a,
        inclino::AnyMode::Rotation(_) => panic!("not the article's mode"),
    }
}

/// The article's settings with form `form` and fallback threshold `rz_threshold`,
/// right-handed axes.
pub fn article_mode_config(form: Form, rz_threshold: f64) -> inclino::ModeConfig {
    inclino::ModeConfig::Article {
        form,
        rz_threshold,
        axis_map: inclino::AxisMap::RIGHT_HANDED,
    }
}

/// A numeric type's name as the docs write it (f32, I16F16, ...).
pub fn type_name<T: inclino::Scalar>() -> String {
    use inclino::scalar::Format;
    match T::FORMAT {
        Format::Fixed { bits, frac } => format!("I{}F{frac}", bits - frac),
        Format::F32 => "f32".into(),
        Format::F64 => "f64".into(),
    }
}
