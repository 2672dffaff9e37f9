//! PNG plots for reports: line/marker charts of series and particle scatter
//! pictures coloured by a scalar (section views). Text uses the bundled
//! DejaVu Sans font, registered once as `sans-serif`.

use std::fmt::Display;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::register_font;

const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
const SIZE: (u32, u32) = (900, 600);
/// Chart layout in pixels: margin around a chart, heights/widths of label areas.
const MARGIN: u32 = 15;
const X_AREA: u32 = 50;
const Y_AREA: u32 = 75;
/// Series colours (Tableau 10 as `0xRRGGBB`), reused cyclically.
const COLOURS: [u32; 8] = [
    0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f,
];

type Pt = (f64, f64);
type DrawErr = DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;
type Area<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Solid polyline through the points in order.
    Line,
    /// One filled circle per point.
    Markers,
    /// Dashed polyline through the points in order.
    Dashed,
}

/// One data series; an empty label keeps it out of the legend.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

/// A line/marker chart.
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed x range; `None` fits the data with 5 % padding.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None` fits the data with 5 % padding.
    pub y_range: Option<(f64, f64)>,
}

/// Why a plot could not be written; every message names the output path.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("cannot plot {}: no finite data points", .0.display())]
    NoData(PathBuf),
    #[error("cannot plot {}: fixed {} range is not finite and increasing", .0.display(), .1)]
    BadRange(PathBuf, char),
    #[error("failed to draw plot {}: {}", .0.display(), .1)]
    Draw(PathBuf, String),
}

fn draw_err(path: &Path, e: impl Display) -> PlotError {
    PlotError::Draw(path.into(), e.to_string())
}

/// Minimum and maximum of `values`.
fn extent(values: impl Iterator<Item = f64>) -> Pt {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |r, v| {
        (r.0.min(v), r.1.max(v))
    })
}

/// Widens a range by 5 % each side; a single value gets a small span around it.
fn padded((lo, hi): Pt) -> Pt {
    let pad = 0.05 * if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - pad, hi + pad)
}

/// Narrows the segment parameter interval `t` to where `p + t·d` is in `lo..=hi`.
fn clip_axis(t: Pt, p: f64, d: f64, (lo, hi): Pt) -> Pt {
    if d == 0.0 {
        let inside = (lo..=hi).contains(&p);
        return if inside { t } else { (1.0, 0.0) };
    }
    let (ta, tb) = ((lo - p) / d, (hi - p) / d);
    (t.0.max(ta.min(tb)), t.1.min(ta.max(tb)))
}

/// Splits a polyline into the connected pieces inside the box `x` × `y`
/// (Liang–Barsky clipping; plotters itself does not clip to the chart).
fn clipped_runs(points: &[Pt], x: Pt, y: Pt) -> Vec<Vec<Pt>> {
    let mut runs: Vec<Vec<Pt>> = Vec::new();
    for w in points.windows(2) {
        let (a, d) = (w[0], (w[1].0 - w[0].0, w[1].1 - w[0].1));
        let t = clip_axis(clip_axis((0.0, 1.0), a.0, d.0, x), a.1, d.1, y);
        let at = |t: f64| (a.0 + t * d.0, a.1 + t * d.1);
        // Unclipped ends stay exact so that neighbouring segments join up.
        let start = if t.0 > 0.0 { at(t.0) } else { a };
        let end = if t.1 < 1.0 { at(t.1) } else { w[1] };
        match runs.last_mut() {
            _ if t.0 > t.1 => {}
            Some(run) if run.last() == Some(&start) => run.push(end),
            _ => runs.push(vec![start, end]),
        }
    }
    runs
}

/// A white 900×600 PNG canvas titled `title`; returns the area below the title.
fn canvas<'b>(path: &'b Path, title: &str) -> Result<Area<'b>, PlotError> {
    // Text drawing fails at run time unless the font is registered (once).
    static FONT_OK: OnceLock<bool> = OnceLock::new();
    if !*FONT_OK.get_or_init(|| register_font("sans-serif", FontStyle::Normal, FONT).is_ok()) {
        return Err(draw_err(path, "bundled font is invalid"));
    }
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    let err = |e: DrawErr| draw_err(path, e);
    root.fill(&WHITE).map_err(err)?;
    root.margin(10, 0, 0, 0)
        .titled(title, ("sans-serif", 24))
        .map_err(err)
}

/// Builds a chart with the shared layout and draws its mesh and axis labels;
/// ticks that are zero up to rounding print as 0 rather than -0.0.
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    x: Pt,
    y: Pt,
    labels: [&str; 2],
) -> Result<Chart<'a, 'b>, DrawErr> {
    let mut builder = ChartBuilder::on(area);
    builder.margin(MARGIN).x_label_area_size(X_AREA);
    builder.y_label_area_size(Y_AREA);
    let mut chart = builder.build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let tick = |r: std::ops::Range<f64>| {
        let eps = 1e-9 * (r.end - r.start);
        move |v: &f64| RangedCoordf64::format(if v.abs() < eps { &0.0 } else { v })
    };
    let (fx, fy) = (tick(chart.x_range()), tick(chart.y_range()));
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(labels[0]).y_desc(labels[1]);
    mesh.x_label_formatter(&fx).y_label_formatter(&fy);
    mesh.label_style(("sans-serif", 15));
    mesh.axis_desc_style(("sans-serif", 17));
    mesh.light_line_style(RGBColor(235, 235, 235));
    mesh.draw()?;
    Ok(chart)
}

/// Draws the series labels in a framed box in the upper right corner.
fn legend<'b: 'a, 'a>(chart: &mut Chart<'a, 'b>) -> Result<(), DrawErr> {
    let mut legend = chart.configure_series_labels();
    legend.background_style(WHITE.mix(0.9)).border_style(BLACK);
    legend.label_font(("sans-serif", 15));
    legend.position(SeriesLabelPosition::UpperRight);
    legend.draw()
}

/// Writes `plot` as a 900×600 PNG with mesh, axis labels and a legend box.
/// Non-finite points and empty series are skipped and data outside fixed
/// ranges is clipped; fails with [`PlotError::NoData`] if no finite point exists.
pub fn write_png(plot: &Plot, path: &Path) -> Result<(), PlotError> {
    let is_finite = |p: &Pt| p.0.is_finite() && p.1.is_finite();
    let finite: Vec<Vec<Pt>> = (plot.series.iter())
        .map(|s| s.points.iter().copied().filter(is_finite).collect())
        .collect();
    if finite.iter().all(Vec::is_empty) {
        return Err(PlotError::NoData(path.into()));
    }
    let range = |fixed: Option<Pt>, axis: char, coord: fn(&Pt) -> f64| match fixed {
        Some((lo, hi)) if lo.is_finite() && hi.is_finite() && lo < hi => Ok((lo, hi)),
        Some(_) => Err(PlotError::BadRange(path.into(), axis)),
        None => Ok(padded(extent(finite.iter().flatten().map(coord)))),
    };
    let x = range(plot.x_range, 'x', |p| p.0)?;
    let y = range(plot.y_range, 'y', |p| p.1)?;
    let err = |e: DrawErr| draw_err(path, e);
    let area = canvas(path, &plot.title)?;
    let mut chart = chart(&area, x, y, [&plot.x_label, &plot.y_label]).map_err(err)?;
    let mut labelled = false;
    for (i, (series, pts)) in plot.series.iter().zip(&finite).enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let stroke = RGBColor((c >> 16) as u8, (c >> 8) as u8, c as u8).stroke_width(2);
        let inside = |p: &&Pt| (x.0..=x.1).contains(&p.0) && (y.0..=y.1).contains(&p.1);
        let marker = |&p: &Pt| Circle::new(p, 3, stroke.filled());
        let dash = |r| DashedPathElement::new(r, 10, 6, stroke);
        let runs = clipped_runs(pts, x, y).into_iter();
        let anno = match series.style {
            Style::Line => chart.draw_series(runs.map(|r| PathElement::new(r, stroke))),
            Style::Dashed => chart.draw_series(runs.map(dash)),
            Style::Markers => chart.draw_series(pts.iter().filter(inside).map(marker)),
        };
        let anno = anno.map_err(err)?;
        if series.label.is_empty() || pts.is_empty() {
            continue;
        }
        labelled = true;
        anno.label(series.label.as_str());
        anno.legend(move |(x, y)| -> DynElement<_, _> {
            let line = [(x, y), (x + 24, y)];
            match series.style {
                Style::Line => PathElement::new(line, stroke).into_dyn(),
                Style::Dashed => DashedPathElement::new(line, 6, 4, stroke).into_dyn(),
                Style::Markers => Circle::new((x + 12, y), 3, stroke.filled()).into_dyn(),
            }
        });
    }
    if labelled {
        legend(&mut chart).map_err(err)?;
    }
    area.present().map_err(err)
}

/// Jet-like colour map: 0 → dark blue, 0.5 → green, 1 → dark red.
fn jet(t: f64) -> RGBColor {
    let c = |centre: f64| ((1.5 - (4.0 * t - centre).abs()).clamp(0.0, 1.0) * 255.0).round() as u8;
    RGBColor(c(3.0), c(2.0), c(1.0))
}

/// A scatter picture of particles coloured by a scalar (for section views):
/// points `(x, y, value)`, drawn with equal aspect ratio (same metres per
/// pixel on both axes) beside a colour bar titled `value_label`. Points with a
/// non-finite coordinate or value are skipped; none left is [`PlotError::NoData`].
pub fn write_scatter_png(
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64, f64)],
    value_label: &str,
    path: &Path,
) -> Result<(), PlotError> {
    let is_finite = |p: &(f64, f64, f64)| p.0.is_finite() && p.1.is_finite() && p.2.is_finite();
    let pts: Vec<_> = points.iter().copied().filter(is_finite).collect();
    if pts.is_empty() {
        return Err(PlotError::NoData(path.into()));
    }
    let area = canvas(path, title)?;
    let (main, bar) = area.split_horizontally(760);
    // Widen one padded data range so both axes get the same metres per pixel.
    let (w, h) = main.dim_in_pixel();
    let w = f64::from(w - 2 * MARGIN - Y_AREA);
    let h = f64::from(h - 2 * MARGIN - X_AREA);
    let (x, y) = equal_aspect(pts.iter().map(|p| (p.0, p.1)), w, h);
    let err = |e: DrawErr| draw_err(path, e);
    let mut chart = chart(&main, x, y, [x_label, y_label]).map_err(err)?;
    let (v0, v1) = extent(pts.iter().map(|p| p.2));
    let norm = |v: f64| if v1 > v0 { (v - v0) / (v1 - v0) } else { 0.5 };
    let dot = |&(x, y, v): &(f64, f64, f64)| Circle::new((x, y), 2, jet(norm(v)).filled());
    chart.draw_series(pts.iter().map(dot)).map_err(err)?;
    // Colour bar, with the same top and bottom margins as the plotting area.
    let (b0, b1) = if v1 > v0 { (v0, v1) } else { padded((v0, v1)) };
    let mut builder = ChartBuilder::on(&bar);
    builder.margin_top(MARGIN).margin_bottom(MARGIN + X_AREA);
    builder.margin_left(10).margin_right(10);
    builder.set_label_area_size(LabelAreaPosition::Right, 75);
    let mut cbar = builder.build_cartesian_2d(0.0..1.0, b0..b1).map_err(err)?;
    let mut mesh = cbar.configure_mesh();
    mesh.disable_mesh().disable_x_axis().y_desc(value_label);
    mesh.label_style(("sans-serif", 14));
    mesh.axis_desc_style(("sans-serif", 16));
    mesh.draw().map_err(err)?;
    const STEPS: u32 = 128;
    let level = |i: u32| b0 + (b1 - b0) * f64::from(i) / f64::from(STEPS);
    let bands = (0..STEPS).map(|i| {
        let colour = jet((f64::from(i) + 0.5) / f64::from(STEPS));
        Rectangle::new([(0.0, level(i)), (1.0, level(i + 1))], colour.filled())
    });
    cbar.draw_series(bands).map_err(err)?;
    area.present().map_err(err)
}

/// One class of particles in a section picture, drawn in one colour (`0xRRGGBB`).
pub struct Layer {
    pub label: String,
    pub colour: u32,
    pub points: Vec<Pt>,
}

/// Equal-aspect x and y ranges holding `pts` in a plotting area of `w` × `h` pixels.
fn equal_aspect(pts: impl Iterator<Item = Pt> + Clone, w: f64, h: f64) -> (Pt, Pt) {
    let x = padded(extent(pts.clone().map(|p| p.0)));
    let y = padded(extent(pts.map(|p| p.1)));
    let scale = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let grow = |(lo, hi): Pt, px: f64| ((lo + hi - scale * px) / 2.0, (lo + hi + scale * px) / 2.0);
    (grow(x, w), grow(y, h))
}

/// A section picture for engineers: particles in classes (ground, grout, soilcrete...)
/// with a legend, drawn at equal aspect ratio, with optional measured circles
/// `(x, y, radius, label)` and a scale bar of `scale_bar_m` in the lower left corner.
pub fn write_section_png(
    title: &str,
    labels: [&str; 2],
    layers: &[Layer],
    circles: &[(f64, f64, f64, String)],
    scale_bar_m: f64,
    path: &Path,
) -> Result<(), PlotError> {
    let all = layers.iter().flat_map(|l| l.points.iter().copied());
    let finite = |p: &Pt| p.0.is_finite() && p.1.is_finite();
    if !all.clone().any(|p| finite(&p)) {
        return Err(PlotError::NoData(path.into()));
    }
    let area = canvas(path, title)?;
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (
        f64::from(w - 2 * MARGIN - Y_AREA),
        f64::from(h - 2 * MARGIN - X_AREA),
    );
    let (x, y) = equal_aspect(all.filter(finite), w, h);
    let err = |e: DrawErr| draw_err(path, e);
    let mut chart = chart(&area, x, y, labels).map_err(err)?;
    let rgb = |c: u32| RGBColor((c >> 16) as u8, (c >> 8) as u8, c as u8);
    let px = (w / (x.1 - x.0)).max(1e-12);
    for layer in layers.iter().filter(|l| !l.points.is_empty()) {
        let colour = rgb(layer.colour);
        let dot = move |&p: &Pt| Circle::new(p, 2, colour.filled());
        let anno = chart
            .draw_series(layer.points.iter().filter(|p| finite(p)).map(dot))
            .map_err(err)?;
        anno.label(layer.label.as_str());
        anno.legend(move |(x, y)| Circle::new((x + 12, y), 4, colour.filled()));
    }
    for (i, (cx, cy, r, label)) in circles.iter().enumerate() {
        let colour = rgb(COLOURS[3 + i % 5]);
        let ring: Vec<Pt> = (0..=180)
            .map(|k| {
                let t = f64::from(k) / 180.0 * std::f64::consts::TAU;
                (cx + r * t.cos(), cy + r * t.sin())
            })
            .collect();
        let stroke = colour.stroke_width(2);
        let anno = chart
            .draw_series(std::iter::once(DashedPathElement::new(ring, 8, 5, stroke)))
            .map_err(err)?;
        anno.label(label.as_str());
        anno.legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], stroke));
    }
    if scale_bar_m > 0.0 {
        let (x0, y0) = (x.0 + 0.05 * (x.1 - x.0), y.0 + 0.05 * (y.1 - y.0));
        let bar = [(x0, y0), (x0 + scale_bar_m, y0)];
        chart
            .draw_series(std::iter::once(PathElement::new(
                bar,
                BLACK.stroke_width(4),
            )))
            .map_err(err)?;
        let text = format!("{} m", scale_bar_m);
        let lift = 24.0 / px;
        chart
            .draw_series(std::iter::once(Text::new(
                text,
                (x0, y0 + lift),
                ("sans-serif", 15).into_font().color(&BLACK),
            )))
            .map_err(err)?;
    }
    legend(&mut chart).map_err(err)?;
    area.present().map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes with `write` to a temporary file and checks it is a sizeable PNG.
    fn check_png(name: &str, write: impl FnOnce(&Path) -> Result<(), PlotError>) {
        let path = std::env::temp_dir().join(format!("jetgrout-{}-{name}.png", std::process::id()));
        write(&path).expect("plot written");
        let bytes = std::fs::read(&path).expect("PNG exists");
        std::fs::remove_file(&path).ok();
        assert!(bytes.len() > 2000, "PNG too small: {} bytes", bytes.len());
        assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    }

    fn plot(series: Vec<(&str, Style, Vec<Pt>)>, y_range: Option<Pt>) -> Plot {
        let series = series.into_iter();
        let series = series.map(|(l, style, points)| Series {
            label: l.into(),
            points,
            style,
        });
        let (title, x_label, y_label) = ("Test".into(), "t [s]".into(), "u [m]".into());
        Plot {
            title,
            x_label,
            y_label,
            series: series.collect(),
            x_range: None,
            y_range,
        }
    }

    #[test]
    fn line_plot_writes_png() {
        let t = (0..50).map(|i| f64::from(i) * 0.2);
        let sine: Vec<Pt> = t.map(|t| (t, t.sin())).collect();
        let doubled = sine.iter().map(|p| (p.0, 2.0 * p.1)).collect();
        let samples = vec![(1.0, 0.5), (f64::NAN, 1.0), (3.0, -0.5)];
        let series = vec![
            ("sine", Style::Line, sine),
            ("doubled (clipped)", Style::Dashed, doubled),
            ("samples", Style::Markers, samples),
            ("empty", Style::Line, Vec::new()),
        ];
        check_png("line", |path| {
            write_png(&plot(series, Some((-1.5, 1.5))), path)
        });
    }

    #[test]
    fn scatter_writes_png() {
        let grid = (0..400).map(|i| (f64::from(i % 40) * 0.01 - 0.2, f64::from(i / 40) * 0.01));
        let pts: Vec<_> = grid.map(|(x, y)| (x, y, 1e5 * (x * x + y))).collect();
        check_png("scatter", |path| {
            write_scatter_png("Section", "x [m]", "z [m]", &pts, "p [Pa]", path)
        });
    }

    #[test]
    fn section_writes_png() {
        let ring = |r: f64| (0..60).map(move |k| (r * f64::from(k).cos(), r * f64::from(k).sin()));
        let layers = vec![
            Layer {
                label: "ground".into(),
                colour: 0x8c564b,
                points: ring(0.4).collect(),
            },
            Layer {
                label: "soilcrete".into(),
                colour: 0xff7f0e,
                points: ring(0.2).collect(),
            },
        ];
        let circle = vec![(0.0, 0.0, 0.25, "D = 0.50 m".to_string())];
        check_png("section", |path| {
            write_section_png("Top view", ["x [m]", "y [m]"], &layers, &circle, 0.1, path)
        });
    }

    #[test]
    fn no_finite_points_is_error() {
        let path = std::env::temp_dir().join("jetgrout-no-data.png");
        let nan_points = vec![(f64::NAN, 1.0), (0.0, f64::INFINITY)];
        let nan = vec![("nan", Style::Line, nan_points)];
        let err = write_png(&plot(nan, None), &path).expect_err("no finite data");
        assert!(err.to_string().contains(&*path.to_string_lossy()), "{err}");
        assert!(write_scatter_png("", "", "", &[(0.0, 0.0, f64::NAN)], "", &path).is_err());
    }

    #[test]
    fn clipping_cuts_lines_at_the_box() {
        let b = (0.0, 1.0);
        let runs = clipped_runs(&[(0.5, 0.5), (1.5, 0.5), (0.5, 0.25), (0.75, 0.25)], b, b);
        let rejoined = vec![(1.0, 0.375), (0.5, 0.25), (0.75, 0.25)];
        assert_eq!(runs, [vec![(0.5, 0.5), (1.0, 0.5)], rejoined]);
        assert!(clipped_runs(&[(2.0, 2.0), (3.0, 3.0)], b, b).is_empty());
        let on_edge = clipped_runs(&[(0.0, 0.0), (2.0, 0.0)], b, b);
        assert_eq!(on_edge, [vec![(0.0, 0.0), (1.0, 0.0)]]);
    }
}
