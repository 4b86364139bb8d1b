//! Basin outputs: `basins.csv`, `attractors.csv`, `basins.svg` and
//! `index.html` (pure functions of [`Basins`]).

use plotters::prelude::*;

use crate::analysis::basins::Basins;
use crate::error::OutputError;
use crate::report::files::Files;
use crate::report::plot::PALETTE;
use crate::trace::csv::number;

/// The files of `capsim basins`'s directory, which [`files`] makes.
pub const FILES: [&str; 4] = ["basins.csv", "attractors.csv", "basins.svg", "index.html"];

/// Every file of `capsim basins`'s directory ([`FILES`]) for the basins `b` of `scene`.
pub fn files(scene: &str, b: &Basins) -> Result<Files, OutputError> {
    let mut files = Files::new();
    let [cells, attractors, svg, index] = FILES;
    files.add(cells, basins_csv(b).map_err(OutputError::encode(cells))?);
    files.add(attractors, attractors_csv(b).map_err(OutputError::encode(attractors))?);
    files.add(svg, basins_svg(b)?);
    let page = crate::report::html::figures_index(
        &format!("capsim basins {scene}"),
        &[("which attractor each initial condition reaches", svg)],
        &files,
        &[],
    )?;
    files.add(index, page);
    Ok(files)
}

/// `basins.csv`: one row per initial condition.
pub fn basins_csv(b: &Basins) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record(["i", "j", "theta_rad", "theta_dot_rad_s", "attractor", "outcome"])?;
    for c in &b.cells {
        w.write_record([
            c.i.to_string(),
            c.j.to_string(),
            number(c.theta_rad),
            number(c.theta_dot_rad_s),
            c.attractor.map_or(String::new(), |a| a.to_string()),
            c.outcome.clone(),
        ])?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `attractors.csv`: one row per attractor (its first section point).
pub fn attractors_csv(b: &Basins) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record([
        "attractor",
        "period",
        "avg_velocity_m_s",
        "direction",
        "theta_rad",
        "theta_dot_rad_s",
        "x_dot_m_s",
        "cells",
        "basin_fraction",
    ])?;
    let n = b.cells.len().max(1) as f64;
    for a in &b.attractors {
        let p = a.points.first().copied().unwrap_or([f64::NAN; 3]);
        w.write_record([
            a.id.to_string(),
            a.period.to_string(),
            number(a.avg_velocity_m_s),
            a.direction.clone(),
            number(p[0]),
            number(p[1]),
            number(p[2]),
            a.cells.to_string(),
            number(a.cells as f64 / n),
        ])?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `basins.svg`: each cell coloured by its attractor (grey: none).
pub fn basins_svg(b: &Basins) -> Result<String, OutputError> {
    super::plot::svg_text("basins.svg", (760, 640), |root| draw_basins(root, b))
}

fn draw_basins(
    root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    b: &Basins,
) -> super::plot::DrawResult {
    root.fill(&WHITE)?;
    let half = |a: &crate::analysis::basins::Axis| {
        if a.n > 1 { 0.5 * (a.to - a.from) / (a.n - 1) as f64 } else { 0.5 }
    };
    let (hx, hy) = (half(&b.theta), half(&b.theta_dot));
    let legend: Vec<String> = b
        .attractors
        .iter()
        .map(|a| {
            format!(
                "{}: period {}, {:.3e} m/s ({})",
                a.id, a.period, a.avg_velocity_m_s, a.direction
            )
        })
        .collect();
    let mut chart = ChartBuilder::on(root)
        .caption("basins of attraction", ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (b.theta.from - hx)..(b.theta.to + hx),
            (b.theta_dot.from - hy)..(b.theta_dot.to + hy),
        )?;
    chart.configure_mesh().x_desc("theta(0) [rad]").y_desc("theta_dot(0) [rad/s]").draw()?;
    let color =
        |a: Option<usize>| a.map_or(RGBColor(190, 190, 190), |k| PALETTE[k % PALETTE.len()]);
    chart.draw_series(b.cells.iter().map(|c| {
        let (x, y) = (c.theta_rad, c.theta_dot_rad_s);
        Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], color(c.attractor).filled())
    }))?;
    for (k, text) in legend.iter().enumerate() {
        let style = ("sans-serif", 13).into_font().color(&color(Some(k)));
        root.draw(&Text::new(text.clone(), (80, 40 + 16 * k as i32), style))?;
    }
    Ok(())
}
