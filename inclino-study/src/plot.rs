//! SVG plots (plotters, SVG backend): error over time, error and deviation against precision,
//! and the wGyro sweep. Axes are scaled to the data, legends sit beside the plot (so they need
//! no headroom), precisions are in order of resolution and shown as points (a categorical axis
//! has no "between"), and series that coincide exactly are drawn once under all their names.

use std::path::Path;

use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::configs::{self, Precision, Variant};
use crate::model::{find, Outcome};
use crate::peers::Peer;
use crate::study::Method;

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

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(0, 0, 0),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn precision_color(p: Precision) -> RGBColor {
    let k = Precision::ALL.iter().position(|q| *q == p).unwrap_or(0);
    PALETTE[k % PALETTE.len()]
}

/// Peer colours, apart from the precisions' (the first seven of the palette).
fn peer_color(p: &Peer) -> RGBColor {
    match p {
        Peer::Madgwick { .. } => RGBColor(128, 0, 0),
        Peer::Mahony { .. } => RGBColor(23, 190, 207),
        Peer::AccelOnly => RGBColor(160, 160, 160),
        Peer::GyroOnly => RGBColor(0, 0, 0),
    }
}

/// How a series is marked.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Mark {
    /// A line (continuous x).
    Line,
    /// Dots.
    Dot,
    /// Triangles.
    Triangle,
}

/// One series: its names, colour, mark and points.
struct Curve {
    names: Vec<String>,
    color: RGBColor,
    mark: Mark,
    points: Vec<(f64, f64)>,
}

impl Curve {
    fn new(name: String, color: RGBColor, mark: Mark, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            names: vec![name],
            color,
            mark,
            points,
        }
    }
    fn label(&self) -> String {
        self.names.join(" = ")
    }
}

/// Merges the series whose points are the same (y exactly, x as `same_x` says): drawn once,
/// named by all.
fn merge_by(curves: Vec<Curve>, same_x: fn(f64, f64) -> bool) -> Vec<Curve> {
    let mut out: Vec<Curve> = Vec::new();
    for c in curves {
        let same = |o: &Curve| {
            o.points.len() == c.points.len()
                && o.points
                    .iter()
                    .zip(&c.points)
                    .all(|(a, b)| same_x(a.0, b.0) && a.1.to_bits() == b.1.to_bits())
        };
        match out.iter_mut().find(|o| same(o)) {
            Some(o) => o.names.extend(c.names),
            None => out.push(c),
        }
    }
    out
}

/// Merges the series whose points are exactly the same.
fn merge_identical(curves: Vec<Curve>) -> Vec<Curve> {
    merge_by(curves, |a, b| a.to_bits() == b.to_bits())
}

fn e<E: std::fmt::Debug>(err: E) -> anyhow::Error {
    anyhow!("plot: {err:?}")
}

/// The range of the y values, padded by 5 % of its span on each side (linear axes).
fn y_range(curves: &[Curve]) -> (f64, f64) {
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &(_, y)| {
            (l.min(y), h.max(y))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(hi.abs() * 1e-3).max(1e-9);
    ((lo - pad).max(0.0), hi + pad)
}

/// The legend in its own panel beside the plot.
fn legend(area: &DrawingArea<SVGBackend<'_>, Shift>, curves: &[Curve]) -> anyhow::Result<()> {
    let font = ("sans-serif", 12).into_font();
    for (i, c) in curves.iter().enumerate() {
        let y = 40 + 18 * i as i32;
        let col = c.color;
        match c.mark {
            Mark::Line => area
                .draw(&PathElement::new(
                    vec![(4, y), (22, y)],
                    col.stroke_width(2),
                ))
                .map_err(e)?,
            Mark::Dot => area
                .draw(&Circle::new((13, y), 4, col.filled()))
                .map_err(e)?,
            Mark::Triangle => area
                .draw(&TriangleMarker::new((13, y), 5, col.filled()))
                .map_err(e)?,
        }
        area.draw(&Text::new(c.label(), (28, y - 6), font.clone()))
            .map_err(e)?;
    }
    Ok(())
}

/// Draws the curves on a chart.
fn draw<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    curves: &[Curve],
) -> anyhow::Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for c in curves {
        let col = c.color;
        match c.mark {
            Mark::Line => {
                chart
                    .draw_series(LineSeries::new(
                        c.points.iter().copied(),
                        col.stroke_width(1),
                    ))
                    .map_err(e)?;
            }
            Mark::Dot => {
                chart
                    .draw_series(c.points.iter().map(|&p| Circle::new(p, 4, col.filled())))
                    .map_err(e)?;
            }
            Mark::Triangle => {
                chart
                    .draw_series(
                        c.points
                            .iter()
                            .map(|&p| TriangleMarker::new(p, 5, col.filled())),
                    )
                    .map_err(e)?;
            }
        }
    }
    Ok(())
}

/// The root split into the plot (left) and the legend panel (right).
fn panels(
    path: &Path,
    size: (u32, u32),
    legend_width: u32,
) -> anyhow::Result<(
    DrawingArea<SVGBackend<'_>, Shift>,
    DrawingArea<SVGBackend<'_>, Shift>,
)> {
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    Ok(root.split_horizontally(size.0 - legend_width))
}

/// Error over time for one recording: inclino's article configuration in f64,
/// `Config::rotation()` in every precision, and the peers at their default parameters. Each
/// point is the largest error in its bucket.
pub fn error_over_time(o: &Outcome, rec: usize, path: &Path) -> anyhow::Result<()> {
    let mut curves = Vec::new();
    for r in o.results.iter().filter(|r| r.job.rec == rec) {
        let Some(s) = &r.series else { continue };
        let (label, color) = match r.job.method {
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
        curves.push(Curve::new(label, color, Mark::Line, s.clone()));
    }
    let curves = merge_identical(curves);
    let (t0, t1) = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &(t, _)| {
            (a.min(t), b.max(t))
        });
    let (t0, t1) = if t0 < t1 { (t0, t1) } else { (0.0, 1.0) };
    let (_, ymax) = y_range(&curves);
    let (plot, side) = panels(path, (1300, 520), 340)?;
    let mut chart = ChartBuilder::on(&plot)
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
        .build_cartesian_2d(t0..t1, 0.0..ymax.min(180.0))
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("inclination error (°)")
        .draw()
        .map_err(e)?;
    draw(&mut chart, &curves)?;
    legend(&side, &curves)?;
    plot.present().map_err(e)
}

/// RMSE over moving rows (linear axis) or deviation from f64 (log axis) against precision,
/// one series per recording and headline configuration (the article's method as dots,
/// `Config::rotation()` as triangles).
pub fn against_precision(o: &Outcome, path: &Path, deviation: bool) -> anyhow::Result<()> {
    let precisions: Vec<Precision> = o
        .precisions()
        .into_iter()
        .filter(|p| !deviation || *p != Precision::F64)
        .collect();
    let methods = [
        (Variant::article(), Mark::Dot, "article"),
        (
            Variant::rotation_tuned(),
            Mark::Triangle,
            "Config::rotation()",
        ),
    ];
    let trials = o.trials();
    let n = (trials.len() * methods.len()) as f64;
    let mut curves = Vec::new();
    for (k, t) in trials.iter().enumerate() {
        for (m, (v, mark, name)) in methods.iter().enumerate() {
            // A small offset per series, so that close points stay visible.
            let j = (k * methods.len() + m) as f64;
            let dx = 0.5 * (j - (n - 1.0) / 2.0) / n.max(1.0);
            let pts: Vec<(f64, f64)> = precisions
                .iter()
                .enumerate()
                .filter_map(|(i, &p)| {
                    let st = find(&o.lines, t, &Method::Inclino(p, *v))?
                        .stats
                        .as_ref()
                        .ok()?;
                    let y = if deviation {
                        st.dev?.rms()
                    } else {
                        st.moving.rms()
                    };
                    (y.is_finite() && (!deviation || y > 0.0)).then_some((i as f64 + dx, y))
                })
                .collect();
            if !pts.is_empty() {
                curves.push(Curve::new(
                    format!("{t} {name}"),
                    PALETTE[k % PALETTE.len()],
                    *mark,
                    pts,
                ));
            }
        }
    }
    // Identical values at identical precisions (compared without the per-series offsets) are
    // drawn once, at the first series' offset.
    let curves = merge_by(curves, |a, b| a.round() == b.round());
    let names: Vec<&'static str> = precisions.iter().map(|p| p.name()).collect();
    let xr = -0.5..(precisions.len() as f64 - 0.5);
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
    let (plot, side) = panels(path, (1300, 620), 420)?;
    let mut b = ChartBuilder::on(&plot);
    b.margin(12).x_label_area_size(40).y_label_area_size(65);
    if deviation {
        b.caption(
            "Deviation from the f64 run, RMS (article: dots; Config::rotation(): triangles)",
            ("sans-serif", 18),
        );
        let (lo, hi) = curves
            .iter()
            .flat_map(|c| c.points.iter())
            .fold((f64::INFINITY, 0.0f64), |(l, h), &(_, y)| {
                (l.min(y), h.max(y))
            });
        let (lo, hi) = if lo.is_finite() && hi > 0.0 {
            (lo / 1.5, hi * 1.5)
        } else {
            (1e-6, 1.0)
        };
        let mut chart = b.build_cartesian_2d(xr, (lo..hi).log_scale()).map_err(e)?;
        chart
            .configure_mesh()
            .x_labels(precisions.len() * 4)
            .x_label_formatter(&fmt_x)
            .y_desc("deviation from f64, RMS (°, log)")
            .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
            .draw()
            .map_err(e)?;
        draw(&mut chart, &curves)?;
    } else {
        b.caption(
            "RMSE over moving rows against precision (article: dots; Config::rotation(): triangles)",
            ("sans-serif", 18),
        );
        let (lo, hi) = y_range(&curves);
        let mut chart = b.build_cartesian_2d(xr, lo..hi).map_err(e)?;
        chart
            .configure_mesh()
            .x_labels(precisions.len() * 4)
            .x_label_formatter(&fmt_x)
            .y_desc("RMSE moving (°)")
            .draw()
            .map_err(e)?;
        draw(&mut chart, &curves)?;
    }
    legend(&side, &curves)?;
    plot.present().map_err(e)
}

/// RMSE over moving rows against wGyro (log axis), f64, one line per recording.
pub fn wgyro_sweep(o: &Outcome, path: &Path) -> anyhow::Result<()> {
    let mut curves = Vec::new();
    for (k, t) in o.trials().into_iter().enumerate() {
        let pts: Vec<(f64, f64)> = configs::w_sweep()
            .into_iter()
            .filter_map(|(w, v)| {
                let l = find(&o.lines, &t, &Method::Inclino(Precision::F64, v))?;
                let y = l.stats.as_ref().ok()?.moving.rms();
                y.is_finite().then_some((w, y))
            })
            .collect();
        if !pts.is_empty() {
            curves.push(Curve::new(t, PALETTE[k % PALETTE.len()], Mark::Line, pts));
        }
    }
    let curves = merge_identical(curves);
    let (lo, hi) = y_range(&curves);
    let w = configs::W_SWEEP;
    let (w0, w1) = (w[0] * 0.9, w[w.len() - 1] * 1.1);
    let (plot, side) = panels(path, (1200, 520), 340)?;
    let mut chart = ChartBuilder::on(&plot)
        .caption(
            "wGyro sweep, f64, form A (RMSE over moving rows; dots: the measured weights)",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d((w0..w1).log_scale(), lo..hi)
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc("wGyro (log)")
        .y_desc("RMSE moving (°)")
        .draw()
        .map_err(e)?;
    draw(&mut chart, &curves)?;
    for c in &curves {
        let col = c.color;
        chart
            .draw_series(c.points.iter().map(|&p| Circle::new(p, 3, col.filled())))
            .map_err(e)?;
    }
    legend(&side, &curves)?;
    plot.present().map_err(e)
}

/// Writes every plot into `dir`.
pub fn write_all(o: &Outcome, dir: &Path) -> anyhow::Result<()> {
    against_precision(o, &dir.join("error_vs_precision.svg"), false)?;
    against_precision(o, &dir.join("deviation_vs_precision.svg"), true)?;
    wgyro_sweep(o, &dir.join("wgyro_sweep.svg"))?;
    for i in 0..o.recs.len() {
        error_over_time(o, i, &dir.join(time_plot_name(&o.recs[i].name)))?;
    }
    Ok(())
}
