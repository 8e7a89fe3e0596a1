//! SVG plots (plotters, SVG backend): error over time, error and deviation against precision,
//! and the wGyro sweep.

use std::path::Path;

use plotters::prelude::*;

use crate::configs::{Precision, Variant, W_SWEEP};
use crate::peers::Peer;
use crate::report::{find, Outcome, POOLED};
use crate::study::{Method, Series};

/// File name of the error-over-time plot of a recording.
pub fn time_plot_name(trial: &str) -> String {
    let safe: String = trial
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("error_over_time_{safe}.svg")
}

fn precision_color(p: Precision) -> RGBColor {
    match p {
        Precision::F64 => RGBColor(0, 0, 0),
        Precision::F32 => RGBColor(31, 119, 180),
        Precision::I16F16 => RGBColor(44, 160, 44),
        Precision::I4F28 => RGBColor(255, 127, 14),
        Precision::I4F12 => RGBColor(214, 39, 40),
        Precision::I8F24 => RGBColor(0, 90, 0),
        Precision::I6F10 => RGBColor(120, 0, 120),
    }
}

fn peer_color(p: &Peer) -> RGBColor {
    match p {
        Peer::Madgwick { .. } => RGBColor(148, 103, 189),
        Peer::Mahony { .. } => RGBColor(23, 190, 207),
        Peer::AccelOnly => RGBColor(160, 160, 160),
        Peer::GyroOnly => RGBColor(140, 86, 75),
    }
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(0, 0, 0),
];

type PlotResult = Result<(), String>;

fn e<E: std::fmt::Debug>(err: E) -> String {
    format!("plot: {err:?}")
}

/// Error over time for one recording: inclino's article configuration in every precision, and
/// the peers at their default parameters. Each point is the largest error in its bucket.
pub fn error_over_time(o: &Outcome, rec: usize, path: &Path) -> PlotResult {
    let mut series: Vec<(String, RGBColor, &Series)> = Vec::new();
    for r in o.results.iter().filter(|r| r.job.rec == rec) {
        let Some(s) = &r.series else { continue };
        let (label, color) = match r.job.method {
            // The article's method in f64 only (its other precisions are in the deviation
            // plot); the tuned rotation mode in every precision.
            Method::Inclino(p, v) if v.is_article_mode() && p != Precision::F64 => continue,
            Method::Inclino(_, v) if v.is_article_mode() => (
                "inclino f64 article (wGyro 10)".to_string(),
                RGBColor(120, 120, 0),
            ),
            Method::Inclino(p, _) => (
                format!("inclino {} Config::rotation()", p.name()),
                precision_color(p),
            ),
            Method::Peer(peer) => (
                format!("{} {}", peer.name(), peer.options()),
                peer_color(&peer),
            ),
        };
        series.push((label, color, s));
    }
    let (t0, t1, ymax) = series.iter().flat_map(|s| s.2.iter()).fold(
        (f64::INFINITY, f64::NEG_INFINITY, 1.0f64),
        |(a, b, m), &(t, v)| (a.min(t), b.max(t), m.max(v)),
    );
    let (t0, t1) = if t0 < t1 { (t0, t1) } else { (0.0, 1.0) };
    let ymax = ymax.min(180.0) * 1.05;
    let root = SVGBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: inclination error over time (max per {:.2} s bucket)",
                o.recs[rec].name,
                (t1 - t0) / 1000.0
            ),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(t0..t1, 0.0..ymax)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("inclination error (deg)")
        .draw()
        .map_err(e)?;
    for (label, color, s) in series {
        chart
            .draw_series(LineSeries::new(s.iter().copied(), color.stroke_width(1)))
            .map_err(e)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    root.present().map_err(e)
}

fn trials(o: &Outcome) -> Vec<String> {
    let mut v: Vec<String> = o.recs.iter().map(|r| r.name.clone()).collect();
    if o.lines.iter().any(|l| l.trial == POOLED) {
        v.push(POOLED.into());
    }
    v
}

/// One line of a precision plot: solid with dots (article) or thin with triangles (rotation).
fn draw_line<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    label: &str,
    k: usize,
    rot: bool,
    pts: &[(f64, f64)],
) -> PlotResult
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let c = PALETTE[k % PALETTE.len()];
    let width = if rot { 1 } else { 2 };
    let s = chart
        .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(width)))
        .map_err(e)?
        .label(label.to_string());
    if rot {
        s.legend(move |(x, y)| TriangleMarker::new((x + 9, y), 4, c.filled()));
        chart
            .draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 4, c.filled())))
            .map_err(e)?;
    } else {
        s.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
            .map_err(e)?;
    }
    Ok(())
}

/// RMSE over moving rows (linear axis) or deviation from f64 (log axis) against precision,
/// one line per recording and method (the article's configuration, `Config::rotation()`).
pub fn against_precision(o: &Outcome, path: &Path, deviation: bool) -> PlotResult {
    let precisions: Vec<Precision> = if deviation {
        Precision::ALL[1..].to_vec()
    } else {
        Precision::ALL.to_vec()
    };
    // (label, colour index, rotation mode?, points)
    let mut lines: Vec<(String, usize, bool, Series)> = Vec::new();
    let trials_methods = trials(o).into_iter().enumerate().flat_map(|(k, t)| {
        [
            (k, t.clone(), Variant::article(), false),
            (k, t.clone(), Variant::rotation_tuned(), true),
        ]
    });
    for (k, t, v, rot) in trials_methods {
        let pts: Vec<(f64, f64)> = precisions
            .iter()
            .enumerate()
            .filter_map(|(i, &p)| {
                let l = find(&o.lines, &t, &Method::Inclino(p, v))?;
                let st = l.stats.as_ref().ok()?;
                let v = if deviation {
                    st.dev?.rms()
                } else {
                    st.moving.rms()
                };
                v.is_finite().then_some((i as f64, v))
            })
            .collect();
        if !pts.is_empty() {
            let label = if rot {
                format!("{t} Config::rotation()")
            } else {
                format!("{t} article")
            };
            lines.push((label, k, rot, pts));
        }
    }
    let root = SVGBackend::new(path, (1000, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let names: Vec<&'static str> = precisions.iter().map(|p| p.name()).collect();
    let xr = -0.3..(precisions.len() as f64 - 0.7);
    let fmt_x = |x: &f64| {
        let i = x.round();
        if (x - i).abs() < 1e-6 && i >= 0.0 {
            names
                .get(i as usize)
                .map_or(String::new(), |s| s.to_string())
        } else {
            String::new()
        }
    };
    let mut b = ChartBuilder::on(&root);
    b.margin(12).x_label_area_size(40).y_label_area_size(65);
    if deviation {
        b.caption(
            "Deviation from the f64 run, RMS (article: solid; Config::rotation(): thin, triangles)",
            ("sans-serif", 18),
        );
        let (lo, hi) = lines
            .iter()
            .flat_map(|l| l.3.iter())
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &(_, v)| {
                (if v > 0.0 { lo.min(v) } else { lo }, hi.max(v))
            });
        let lo = if lo.is_finite() { lo / 3.0 } else { 1e-6 };
        let hi = (hi * 3000.0).max(lo * 10.0);
        let mut chart = b.build_cartesian_2d(xr, (lo..hi).log_scale()).map_err(e)?;
        chart
            .configure_mesh()
            .x_labels(precisions.len() * 4)
            .x_label_formatter(&fmt_x)
            .y_desc("deviation from f64, RMS (deg, log)")
            .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
            .draw()
            .map_err(e)?;
        for (t, k, rot, pts) in &lines {
            let pts: Vec<(f64, f64)> = pts.iter().map(|&(x, v)| (x, v.max(lo))).collect();
            draw_line(&mut chart, t, *k, *rot, &pts)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    } else {
        b.caption(
            "RMSE over moving rows against precision (article: solid; Config::rotation(): thin, triangles)",
            ("sans-serif", 18),
        );
        let hi = lines
            .iter()
            .flat_map(|l| l.3.iter())
            .fold(1.0f64, |m, &(_, v)| m.max(v))
            * 2.3;
        let mut chart = b.build_cartesian_2d(xr, 0.0..hi).map_err(e)?;
        chart
            .configure_mesh()
            .x_labels(precisions.len() * 4)
            .x_label_formatter(&fmt_x)
            .y_desc("RMSE moving (deg)")
            .draw()
            .map_err(e)?;
        for (t, k, rot, pts) in &lines {
            draw_line(&mut chart, t, *k, *rot, pts)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)
}

/// RMSE over moving rows against wGyro (log axis), f64, one line per recording.
pub fn wgyro_sweep(o: &Outcome, path: &Path) -> PlotResult {
    let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for t in trials(o) {
        let pts: Vec<(f64, f64)> = W_SWEEP
            .iter()
            .filter_map(|&w| {
                let l = find(
                    &o.lines,
                    &t,
                    &Method::Inclino(Precision::F64, Variant::article().with_w(w)),
                )?;
                let v = l.stats.as_ref().ok()?.moving.rms();
                v.is_finite().then_some((w, v))
            })
            .collect();
        if !pts.is_empty() {
            lines.push((t, pts));
        }
    }
    let hi = lines
        .iter()
        .flat_map(|l| l.1.iter())
        .fold(1.0f64, |m, &(_, v)| m.max(v))
        * 1.45;
    let root = SVGBackend::new(path, (900, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let w0 = W_SWEEP[0] * 0.8;
    let w1 = W_SWEEP[W_SWEEP.len() - 1] * 1.25;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "wGyro sweep, f64, form A (RMSE over moving rows)",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d((w0..w1).log_scale(), 0.0..hi)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("wGyro (log)")
        .y_desc("RMSE moving (deg)")
        .draw()
        .map_err(e)?;
    for (i, (t, pts)) in lines.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
            .map_err(e)?
            .label(t.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
            .map_err(e)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    root.present().map_err(e)
}

/// Writes every plot into `dir`.
pub fn write_all(o: &Outcome, dir: &Path) -> PlotResult {
    against_precision(o, &dir.join("error_vs_precision.svg"), false)?;
    against_precision(o, &dir.join("deviation_vs_precision.svg"), true)?;
    wgyro_sweep(o, &dir.join("wgyro_sweep.svg"))?;
    for i in 0..o.recs.len() {
        error_over_time(o, i, &dir.join(time_plot_name(&o.recs[i].name)))?;
    }
    Ok(())
}
