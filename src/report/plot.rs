//! SVG plots with plotters (SVG backend: no system fonts needed), rendered
//! to text; each takes the file name it will have, for its error messages.

use plotters::prelude::*;
pub use plotters::style::RGBColor;

use crate::error::OutputError;
use crate::model::Mode;

/// One line of a panel.
pub struct Series<'a> {
    /// Legend label.
    pub name: &'a str,
    /// (x, y) points in drawing order, in the panel's units.
    pub points: Vec<(f64, f64)>,
    /// Line or dot colour.
    pub color: RGBColor,
}

/// One chart of a figure; `log_y` plots log10 of the values.
pub struct Panel<'a> {
    /// Chart title.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: &'a str,
    /// Label of the vertical axis.
    pub y_label: String,
    /// The lines drawn in the chart.
    pub series: Vec<Series<'a>>,
    /// Plot log10 of the y values.
    pub log_y: bool,
    /// Draw points instead of lines (Poincaré sections, bifurcation diagrams).
    pub dots: bool,
}

impl<'a> Series<'a> {
    /// A series of `points` named `name` in `color`.
    pub fn new(name: &'a str, points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series { name, points, color }
    }
}

impl<'a> Panel<'a> {
    /// A chart of `series` drawn as lines on a linear y axis.
    pub fn lines(
        title: impl Into<String>,
        x_label: &'a str,
        y_label: impl Into<String>,
        series: Vec<Series<'a>>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label,
            y_label: y_label.into(),
            series,
            log_y: false,
            dots: false,
        }
    }

    /// The same chart on a log10 y axis.
    pub fn log_y(self) -> Self {
        Panel { log_y: true, ..self }
    }

    /// The same chart drawn as dots.
    pub fn dots(self) -> Self {
        Panel { dots: true, ..self }
    }
}

/// Palette blue (also slip+ in mode strips).
pub const BLUE_: RGBColor = RGBColor(31, 119, 180);
/// Palette orange (also slip− in mode strips).
pub const ORANGE_: RGBColor = RGBColor(255, 127, 14);
/// Palette green.
pub const GREEN_: RGBColor = RGBColor(44, 160, 44);
/// Palette red (also stick in mode strips).
pub const RED_: RGBColor = RGBColor(214, 39, 40);
/// Palette purple.
pub const PURPLE_: RGBColor = RGBColor(148, 103, 189);
/// The five colours above, indexed by series or class number.
pub const PALETTE: [RGBColor; 5] = [BLUE_, ORANGE_, GREEN_, RED_, PURPLE_];

const MAX_POINTS: usize = 1500;

/// Every how many of `n` points a chart draws one (at most 1500
/// drawn per series).
pub fn thin_stride(n: usize) -> usize {
    n.div_ceil(MAX_POINTS).max(1)
}

fn thin(points: &[(f64, f64)], log_y: bool) -> Vec<(f64, f64)> {
    let step = thin_stride(points.len());
    points
        .iter()
        .step_by(step)
        .filter_map(|&(x, y)| {
            let y = if log_y { if y > 0.0 { y.log10() } else { return None } } else { y };
            (x.is_finite() && y.is_finite()).then_some((x, y))
        })
        .collect()
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// Drawing failures, named by the file being drawn.
pub(crate) fn draw_err<E: std::fmt::Display>(name: &str) -> impl Fn(E) -> OutputError + '_ {
    move |e| OutputError::Encode { what: name.to_string(), message: e.to_string() }
}

/// The SVG text `draw` makes on a `size` canvas (`name`: the file it is
/// for, in error messages). Plotters writes it when the backend is dropped.
pub(crate) fn svg_text(
    name: &str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend, plotters::coord::Shift>) -> DrawResult,
) -> Result<String, OutputError> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        draw(&root).map_err(draw_err(name))?;
        root.present().map_err(draw_err(name))?;
    }
    Ok(text)
}

/// Panels stacked vertically in one SVG (`name`: the file it is for).
pub fn panels(name: &str, panels: &[Panel], width: u32) -> Result<String, OutputError> {
    svg_text(name, (width, 300 * panels.len() as u32), |root| draw_panels(root, panels))
}

/// What plotters' SVG backend fails with.
pub(crate) type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;

/// A chart drawn on an SVG area, in f64 coordinates.
pub(crate) type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Margin, x label area and y label area of the line charts, px.
const LINE_CHART: (u32, u32, u32) = (8, 32, 70);

/// A chart on `area` with a sans-serif caption (text, font size), the
/// margin and label areas `(margin, x area, y area)` and the axis ranges.
pub(crate) fn frame<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    (caption, font): (&str, u32),
    (margin, x_area, y_area): (u32, u32, u32),
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<Chart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    ChartBuilder::on(area)
        .caption(caption, ("sans-serif", font))
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x, y)
}

/// The series legend, top left on a translucent white box.
fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>) -> DrawResult {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
}

fn draw_panels(
    root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    panels: &[Panel],
) -> DrawResult {
    root.fill(&WHITE)?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, p) in areas.iter().zip(panels) {
        let data: Vec<Vec<(f64, f64)>> =
            p.series.iter().map(|s| thin(&s.points, p.log_y)).collect();
        let (x0, x1) = range(data.iter().flatten().map(|q| q.0));
        let (y0, y1) = range(data.iter().flatten().map(|q| q.1));
        let mut chart = frame(area, (&p.title, 16), LINE_CHART, x0..x1, y0..y1)?;
        let y_desc = if p.log_y { format!("log10 {}", p.y_label) } else { p.y_label.clone() };
        chart.configure_mesh().x_desc(p.x_label).y_desc(y_desc).light_line_style(WHITE).draw()?;
        for (s, pts) in p.series.iter().zip(data) {
            let color = s.color;
            if p.dots {
                chart
                    .draw_series(pts.iter().map(|&q| Circle::new(q, 1, color.filled())))?
                    .label(s.name)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
            } else {
                chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(1)))?
                    .label(s.name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            }
        }
        legend(&mut chart)?;
    }
    Ok(())
}

fn mode_color(m: Mode) -> RGBColor {
    match m {
        Mode::SlipPos => BLUE_,
        Mode::SlipNeg => ORANGE_,
        Mode::Stick => RED_,
    }
}

/// One row per engine: its contact phases as coloured bars
/// (blue slip+, orange slip−, red stick).
/// (start s, end s, mode) of each contact phase.
pub type Phases = Vec<(f64, f64, Mode)>;

/// An SVG (`name`: its file) with one row per engine of its contact phases
/// as coloured bars (blue slip+, orange slip−, red stick), over [0, `t_end`] s.
pub fn mode_strip(name: &str, rows: &[(&str, Phases)], t_end: f64) -> Result<String, OutputError> {
    let h = 60 + 40 * rows.len() as u32;
    svg_text(name, (900, h), |root| draw_mode_strip(root, rows, t_end))
}

fn draw_mode_strip(
    root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    rows: &[(&str, Phases)],
    t_end: f64,
) -> DrawResult {
    root.fill(&WHITE)?;
    let caption = ("contact mode (blue slip+, orange slip-, red stick)", 14);
    let mut chart = frame(root, caption, (8, 28, 90), 0.0..t_end, 0.0..rows.len() as f64)?;
    let names: Vec<String> = rows.iter().map(|r| r.0.to_string()).collect();
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_labels(rows.len() * 2 + 1)
        .y_label_formatter(&|y| {
            let i = y.floor() as usize;
            if (y - i as f64 - 0.5).abs() < 0.26 {
                names.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .disable_y_mesh()
        .draw()?;
    for (i, (_, phases)) in rows.iter().enumerate() {
        let (y0, y1) = (i as f64 + 0.15, i as f64 + 0.85);
        chart.draw_series(
            phases
                .iter()
                .filter(|p| p.1 > p.0)
                .map(|&(a, b, m)| Rectangle::new([(a, y0), (b, y1)], mode_color(m).filled())),
        )?;
    }
    Ok(())
}

/// A bifurcation diagram (`name`: its file): `dots` (brute-force section
/// points) under branch segments, each drawn solid when `true` (stable) and
/// dashed otherwise.
pub fn branch_diagram(
    name: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    dots: &[(f64, f64)],
    segments: &[(bool, Vec<(f64, f64)>)],
) -> Result<String, OutputError> {
    svg_text(name, (900, 420), |root| {
        root.fill(&WHITE)?;
        let all = || dots.iter().chain(segments.iter().flat_map(|s| s.1.iter()));
        let (x0, x1) = range(all().map(|q| q.0).filter(|v| v.is_finite()));
        let (y0, y1) = range(all().map(|q| q.1).filter(|v| v.is_finite()));
        let mut chart = frame(root, (title, 16), LINE_CHART, x0..x1, y0..y1)?;
        chart.configure_mesh().x_desc(x_label).y_desc(y_label).light_line_style(WHITE).draw()?;
        chart
            .draw_series(
                thin(dots, false).into_iter().map(|q| Circle::new(q, 1, BLUE_.mix(0.6).filled())),
            )?
            .label("sweep (stable attractors)")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE_.filled()));
        let (mut solid_named, mut dashed_named) = (false, false);
        for (stable, pts) in segments {
            if *stable {
                let s = chart.draw_series(LineSeries::new(pts.clone(), BLACK.stroke_width(2)))?;
                if !solid_named {
                    s.label("stable orbit")
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
                    solid_named = true;
                }
            } else {
                let style = RED_.stroke_width(2);
                let s = chart.draw_series(DashedLineSeries::new(pts.clone(), 6, 4, style))?;
                if !dashed_named {
                    s.label("unstable orbit")
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED_));
                    dashed_named = true;
                }
            }
        }
        legend(&mut chart)?;
        Ok(())
    })
}
