//! Time plots as inline SVG, each with a cursor line the player moves.
//!
//! Hand-written rather than plotters: the player must map a time to the plot
//! area's x coordinate, so the page needs the exact plot rectangle, which we
//! fix here and publish in `data-` attributes.

use std::fmt::Write;

use super::escape;
use crate::model::Mode;

/// The SVG's width in user units.
pub const WIDTH: f64 = 900.0;
const LEFT: f64 = 74.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 38.0;
const BOTTOM: f64 = 26.0;

/// The runs' colours, in order (solid run first, then ghosts).
pub const COLORS: [&str; 4] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"];

/// A run's contact phases as (start_s, end_s, mode).
pub type Phases = Vec<(f64, f64, Mode)>;

/// One line: legend text, colour, dash pattern ("" = solid), (t, y) points.
pub struct Line {
    pub name: String,
    pub color: &'static str,
    pub dash: &'static str,
    pub points: Vec<(f64, f64)>,
}

/// Up to 10 round tick values covering [lo, hi].
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return vec![lo];
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| span / s <= 8.0);
    let step = step.unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut out = vec![];
    while t <= hi + 1e-9 * step && out.len() < 12 {
        out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    out
}

fn label(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e4).contains(&a) { format!("{v:.1e}") } else { format!("{v}") }
}

fn fmt_tick(v: f64) -> String {
    // Round to 12 significant digits first: tick arithmetic leaves 0.30000000000000004.
    let r: f64 = format!("{v:.12e}").parse().unwrap_or(v);
    label(r)
}

/// Keep the min and the max of every pixel column, in time order: the line
/// looks the same and has at most two points per pixel.
fn bucket(points: &[(f64, f64)], t0: f64, t1: f64, width: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(2 * width as usize + 4);
    let col = |t: f64| ((t - t0) / (t1 - t0) * width).floor() as i64;
    let mut i = 0;
    while i < points.len() {
        let c = col(points[i].0);
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < points.len() && col(points[j].0) == c {
            if points[j].1 < points[lo].1 {
                lo = j;
            }
            if points[j].1 > points[hi].1 {
                hi = j;
            }
            j += 1;
        }
        out.push(points[lo.min(hi)]);
        if hi != lo {
            out.push(points[lo.max(hi)]);
        }
        i = j;
    }
    out
}

/// The opening tag and the axes of a panel of `height` over t ∈ [t0, t1].
fn frame(title: &str, y_label: &str, (t0, t1): (f64, f64), height: f64) -> String {
    let (x0, x1, y1) = (LEFT, WIDTH - RIGHT, height - BOTTOM);
    let mut s = format!(
        "<svg class=\"plot\" viewBox=\"0 0 {WIDTH} {height}\" data-t0=\"{t0}\" data-t1=\"{t1}\" data-left=\"{x0}\" data-right=\"{x1}\">"
    );
    let _ = write!(
        s,
        "<text x=\"{x0}\" y=\"15\" class=\"title\">{}</text><text x=\"14\" y=\"{}\" class=\"ylabel\" transform=\"rotate(-90 14 {})\">{}</text>",
        escape(title),
        (TOP + y1) / 2.0,
        (TOP + y1) / 2.0,
        escape(y_label)
    );
    let _ = write!(
        s,
        "<rect x=\"{x0}\" y=\"{TOP}\" width=\"{}\" height=\"{}\" class=\"area\"/>",
        x1 - x0,
        y1 - TOP
    );
    for t in ticks(t0, t1) {
        let px = x0 + (t - t0) / (t1 - t0) * (x1 - x0);
        let _ = write!(
            s,
            "<line x1=\"{px:.1}\" x2=\"{px:.1}\" y1=\"{y1}\" y2=\"{}\" class=\"tick\"/><text x=\"{px:.1}\" y=\"{}\" class=\"tlabel\">{}</text>",
            y1 + 4.0,
            y1 + 16.0,
            fmt_tick(t)
        );
    }
    s
}

fn close(height: f64) -> String {
    format!(
        "<line class=\"cursor\" x1=\"{LEFT}\" x2=\"{LEFT}\" y1=\"{TOP}\" y2=\"{}\"/></svg>\n",
        height - BOTTOM
    )
}

fn y_range(lines: &[Line]) -> (f64, f64) {
    let vals = lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)).filter(|v| v.is_finite());
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.06).max(1e-9 * hi.abs().max(lo.abs()).max(1e-30));
    (lo - pad, hi + pad)
}

/// A line plot of `lines` against time, with a legend and a cursor.
pub fn line_plot(title: &str, y_label: &str, t: (f64, f64), lines: &[Line]) -> String {
    let height = 184.0;
    let (x0, x1, y1) = (LEFT, WIDTH - RIGHT, height - BOTTOM);
    let (lo, hi) = y_range(lines);
    let mut s = frame(title, y_label, t, height);
    let py = |y: f64| y1 - (y - lo) / (hi - lo) * (y1 - TOP);
    for v in ticks(lo, hi) {
        let _ = write!(
            s,
            "<line x1=\"{}\" x2=\"{x0}\" y1=\"{:.1}\" y2=\"{:.1}\" class=\"tick\"/><text x=\"{}\" y=\"{:.1}\" class=\"vlabel\">{}</text>",
            x0 - 4.0,
            py(v),
            py(v),
            x0 - 6.0,
            py(v) + 4.0,
            fmt_tick(v)
        );
    }
    let mut lx = x0;
    for l in lines {
        let pts = bucket(&l.points, t.0, t.1, x1 - x0);
        let _ = write!(
            s,
            "<polyline fill=\"none\" stroke=\"{}\" stroke-dasharray=\"{}\" points=\"",
            l.color, l.dash
        );
        for (tt, y) in pts.iter().filter(|p| p.1.is_finite()) {
            let _ = write!(s, "{:.1},{:.1} ", x0 + (tt - t.0) / (t.1 - t.0) * (x1 - x0), py(*y));
        }
        s.push_str("\"/>");
        // Legend: one row under the title, entries as wide as their text.
        let _ = write!(
            s,
            "<line x1=\"{lx}\" x2=\"{}\" y1=\"28\" y2=\"28\" stroke=\"{}\" stroke-dasharray=\"{}\" stroke-width=\"2\"/><text x=\"{}\" y=\"32\" class=\"legend\">{}</text>",
            lx + 18.0,
            l.color,
            l.dash,
            lx + 22.0,
            escape(&l.name)
        );
        lx += 34.0 + 6.2 * l.name.chars().count() as f64;
    }
    s.push_str(&close(height));
    s
}

/// The contact mode of each run as coloured bands (stick grey, slip+ green,
/// slip− red) from the exact switch times.
pub fn mode_strip(t: (f64, f64), rows: &[(&str, Phases)]) -> String {
    let height = TOP + BOTTOM + 22.0 * rows.len() as f64 + 4.0;
    let (x0, x1) = (LEFT, WIDTH - RIGHT);
    let mut s = frame("contact mode: stick (grey), slip+ (green), slip− (red)", "", t, height);
    let px = |v: f64| x0 + (v.clamp(t.0, t.1) - t.0) / (t.1 - t.0) * (x1 - x0);
    for (i, (name, phases)) in rows.iter().enumerate() {
        let y = TOP + 4.0 + 22.0 * i as f64;
        let _ = write!(
            s,
            "<text x=\"{}\" y=\"{}\" class=\"vlabel\">{}</text>",
            x0 - 6.0,
            y + 13.0,
            escape(name)
        );
        for (a, b, m) in phases {
            let c = match m {
                Mode::Stick => "#9e9e9e",
                Mode::SlipPos => "#2ca02c",
                Mode::SlipNeg => "#d62728",
            };
            let w = (px(*b) - px(*a)).max(0.3);
            let _ = write!(
                s,
                "<rect x=\"{:.2}\" y=\"{y}\" width=\"{w:.2}\" height=\"18\" fill=\"{c}\"/>",
                px(*a)
            );
        }
    }
    s.push_str(&close(height));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bucketing_keeps_the_extremes_of_every_column() {
        let pts: Vec<(f64, f64)> =
            (0..10_000).map(|i| (i as f64 * 1e-3, (i as f64 * 0.37).sin())).collect();
        let b = bucket(&pts, 0.0, 10.0, 100.0);
        assert!(b.len() <= 202, "{}", b.len());
        let max = b.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        assert!(max > 0.9999, "the peaks survive: {max}");
    }

    #[test]
    fn ticks_are_round_and_inside() {
        let t = ticks(0.0, 110.0);
        assert_eq!(t.first().copied(), Some(0.0));
        assert!(t.iter().all(|v| (0.0..=110.0).contains(v)));
        assert!(t.len() >= 3);
    }
}
