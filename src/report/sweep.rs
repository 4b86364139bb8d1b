//! Sweep outputs: the files of a sweep or regime map directory (CSVs,
//! manifest, bifurcation plots, heat maps, index.html), rendered from its
//! points. Staging, reading back and merging are `analysis::sweep_store`.

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::analysis::poincare::Section;
use crate::analysis::sweep::{Manifest, SweepPoint, map_csv, poincare_csv, sweep_csv_with};
use crate::analysis::sweep_stream::SectionDots;
use crate::error::OutputError;
use crate::report::files::Files;
use crate::report::plot::{self, Panel, Series};

/// Every how many section points the bifurcation diagram of `rows` section
/// points draws one (as the plot thins any series).
pub fn bifurcation_stride(rows: usize) -> usize {
    plot::thin_stride(rows)
}

/// `bifurcation.svg` (θ and ẋ section points against the parameter, from
/// `dots`: every [`bifurcation_stride`]-th of the points' section points, or
/// all of them) and `avg_velocity.svg`, added to `files`.
pub fn sweep_plots(
    files: &mut Files,
    points: &[SweepPoint],
    dots: &SectionDots,
    param: &str,
) -> Result<(), OutputError> {
    let name = param.rsplit('.').next().unwrap_or(param);
    let panel = |what: &str, y_label: &str, series: Series<'static>| {
        let title = format!("Poincaré section: {what} against {name}");
        Panel::lines(title, name, y_label, vec![series]).dots()
    };
    let bif = [
        panel("theta", "theta [rad]", Series::new("theta", dots.theta.clone(), plot::BLUE_)),
        panel(
            "capsule velocity",
            "x_dot [m/s]",
            Series::new("x_dot", dots.x_dot.clone(), plot::ORANGE_),
        ),
    ];
    files.add("bifurcation.svg", plot::panels("bifurcation.svg", &bif, 900)?);
    let avg = points.iter().map(|p| (p.value, p.section.avg_velocity_m_s)).collect();
    let vel = [Panel::lines(
        format!("average velocity against {name}"),
        name,
        "avg velocity [m/s]",
        vec![Series::new("avg velocity", avg, plot::GREEN_)],
    )];
    files.add("avg_velocity.svg", plot::panels("avg_velocity.svg", &vel, 900)?);
    Ok(())
}

/// One heat map: a cell per grid point coloured by `f` (grey where `f` is
/// not finite).
struct Heat<'a> {
    file: &'a str,
    title: &'a str,
    f: fn(&Section) -> f64,
}

/// The regime map's heat maps: `map_avg_velocity.svg`, `map_stick_fraction.svg`
/// and `map_period.svg` (period; grey = no period up to the longest looked
/// for), added to `files`.
pub fn map_plots(
    files: &mut Files,
    points: &[SweepPoint],
    (param, param2): (&str, &str),
    (values, values2): (&[f64], &[f64]),
) -> Result<(), OutputError> {
    let heats = [
        Heat {
            file: "map_avg_velocity.svg",
            title: "average velocity [m/s]",
            f: |s| s.avg_velocity_m_s,
        },
        Heat { file: "map_stick_fraction.svg", title: "stick fraction", f: |s| s.stick_fraction },
        Heat {
            file: "map_period.svg",
            title: "period [forcing periods]",
            f: |s| s.period.map_or(f64::NAN, |p| p as f64),
        },
    ];
    for h in &heats {
        let svg = plot::svg_text(h.file, (800, 700), |root| {
            heat_map(root, points, h, (param, param2), (values, values2))
        })?;
        files.add(h.file, svg);
    }
    Ok(())
}

fn cell_edges(v: &[f64]) -> Vec<f64> {
    let d = if v.len() > 1 { (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64 } else { 1.0 };
    let d = if d == 0.0 { 1.0 } else { d };
    (0..=v.len()).map(|i| v.first().copied().unwrap_or(0.0) + (i as f64 - 0.5) * d).collect()
}

/// Most cells a heat map draws along an axis: a finer grid draws every
/// k-th value (the cell spanning the ones skipped), so that a figure of a
/// million-point map stays a few MB of SVG (86 bytes a cell), not 86 MB.
pub const MAX_CELLS_PER_AXIS: usize = 400;

/// The stride of an axis of `n` values: 1 up to [`MAX_CELLS_PER_AXIS`].
fn cell_stride(n: usize) -> usize {
    n.div_ceil(MAX_CELLS_PER_AXIS).max(1)
}

fn heat_map(
    root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    points: &[SweepPoint],
    h: &Heat,
    (param, param2): (&str, &str),
    (values, values2): (&[f64], &[f64]),
) -> plot::DrawResult {
    let (e1, e2) = (cell_edges(values), cell_edges(values2));
    let (s1, s2) = (cell_stride(values.len()), cell_stride(values2.len()));
    let vals: Vec<f64> = points.iter().map(|p| (h.f)(&p.section)).collect();
    let (lo, hi) = vals
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (x0, x1) = (e1[0].min(e1[e1.len() - 1]), e1[0].max(e1[e1.len() - 1]));
    let (y0, y1) = (e2[0].min(e2[e2.len() - 1]), e2[0].max(e2[e2.len() - 1]));
    root.fill(&WHITE)?;
    let mut caption = if lo.is_finite() {
        format!("{}: {lo:.4e} (dark) to {hi:.4e} (yellow); grey = none", h.title)
    } else {
        format!("{}: no finite values", h.title)
    };
    if s1 > 1 || s2 > 1 {
        caption.push_str(&format!(" (every {s1} x {s2} values drawn)"));
    }
    let mut chart = plot::frame(root, (&caption, 16), (10, 40, 60), x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc(param).y_desc(param2).disable_mesh().draw()?;
    let n2 = values2.len().max(1);
    let cell = |p: &SweepPoint| (p.index / n2, p.index % n2);
    let drawn = points.iter().zip(&vals).filter(|(p, _)| {
        let (i, j) = cell(p);
        i % s1 == 0 && j % s2 == 0
    });
    chart.draw_series(drawn.map(|(p, &v)| {
        let (i, j) = cell(p);
        let color = if v.is_finite() {
            let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
            ViridisRGB::get_color_normalized(t, 0.0, 1.0)
        } else {
            RGBColor(190, 190, 190)
        };
        let (i1, j1) = ((i + s1).min(e1.len() - 1), (j + s2).min(e2.len() - 1));
        Rectangle::new([(e1[i], e2[j]), (e1[i1], e2[j1])], color.filled())
    }))?;
    Ok(())
}

/// Everything a sweep directory holds, computed from its points: the CSVs,
/// `manifest.json`, and (complete runs only) the plots.
pub struct SweepOutput<'a> {
    /// What produced it.
    pub manifest: &'a Manifest,
    /// The points finished, in index order (for [`SweepOutput::closing`],
    /// without their section points: `dots` has what is drawn of them).
    pub points: &'a [SweepPoint],
    /// The map's value grids (None for a 1-D sweep).
    pub grid: Option<(&'a [f64], &'a [f64])>,
}

impl SweepOutput<'_> {
    /// Every file of the directory, rendered from points held in full.
    pub fn files(&self) -> Result<Files, OutputError> {
        let m = self.manifest;
        let mut files = Files::new();
        self.add_manifest(&mut files)?;
        let sweep = sweep_csv_with(self.points, &m.param, m.param2.as_deref())
            .map_err(OutputError::encode("sweep.csv"))?;
        files.add("sweep.csv", sweep);
        files.add(
            "poincare.csv",
            poincare_csv(self.points).map_err(OutputError::encode("poincare.csv"))?,
        );
        if self.is_map() {
            files.add("map.csv", map_csv(self.points).map_err(OutputError::encode("map.csv"))?);
        }
        let dots = match self.draws_bifurcation() {
            true => {
                let rows = self.points.iter().map(|p| p.section.points.len()).sum();
                SectionDots::of(self.points, bifurcation_stride(rows))
            }
            false => SectionDots::default(),
        };
        self.add_plots(&mut files, &dots)?;
        Ok(files)
    }

    /// What a directory whose CSVs were streamed
    /// ([`crate::analysis::sweep_stream::SweepWriter`]) adds at the end:
    /// `manifest.json` and, complete, the plots and `index.html`. `dots`
    /// matters only when [`SweepOutput::draws_bifurcation`].
    pub fn closing(&self, dots: &SectionDots) -> Result<Files, OutputError> {
        let mut files = Files::new();
        self.add_manifest(&mut files)?;
        self.add_plots(&mut files, dots)?;
        Ok(files)
    }

    /// A regime map (`map.csv` and heat maps), not a 1-D sweep.
    pub fn is_map(&self) -> bool {
        self.manifest.param2.is_some() && self.grid.is_some()
    }

    /// Whether the files include `bifurcation.svg` (a complete 1-D sweep).
    pub fn draws_bifurcation(&self) -> bool {
        self.manifest.complete && !self.is_map()
    }

    fn add_manifest(&self, files: &mut Files) -> Result<(), OutputError> {
        let json = serde_json::to_vec_pretty(self.manifest)
            .map_err(OutputError::encode("manifest.json"))?;
        files.add("manifest.json", json);
        Ok(())
    }

    /// The plots and `index.html` of a complete sweep or map.
    fn add_plots(&self, files: &mut Files, dots: &SectionDots) -> Result<(), OutputError> {
        let m = self.manifest;
        if let (Some(q), Some(grid)) = (&m.param2, self.grid) {
            if m.complete {
                map_plots(files, self.points, (&m.param, q), grid)?;
                let figs = [
                    ("average velocity", "map_avg_velocity.svg"),
                    ("stick fraction", "map_stick_fraction.svg"),
                    ("period", "map_period.svg"),
                ];
                let title = format!("capsim regime map: {} × {q} ({})", m.param, m.scene);
                let page = crate::report::html::figures_index(&title, &figs, files, &[])?;
                files.add("index.html", page);
            }
        } else if m.complete {
            sweep_plots(files, self.points, dots, &m.param)?;
            let figs = [
                ("Poincaré section against the parameter", "bifurcation.svg"),
                ("average velocity", "avg_velocity.svg"),
            ];
            let title = format!("capsim sweep: {} ({})", m.param, m.scene);
            let page = crate::report::html::figures_index(&title, &figs, files, &[])?;
            files.add("index.html", page);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{MAX_CELLS_PER_AXIS, map_plots};
    use crate::analysis::poincare::Section;
    use crate::analysis::sweep::SweepPoint;
    use crate::report::files::Files;

    /// The heat maps of an `n1` x `n2` grid (every point a failed section:
    /// grey cells), as SVG text.
    fn svgs(n1: usize, n2: usize) -> Vec<String> {
        let v1: Vec<f64> = (0..n1).map(|i| i as f64).collect();
        let v2: Vec<f64> = (0..n2).map(|j| j as f64).collect();
        let points: Vec<SweepPoint> = (0..n1 * n2)
            .map(|k| SweepPoint {
                index: k,
                value: v1[k / n2],
                value2: Some(v2[k % n2]),
                section: Section::failed("x"),
            })
            .collect();
        let mut files = Files::new();
        map_plots(&mut files, &points, ("a", "b"), (&v1, &v2)).unwrap();
        files.iter().map(|(_, b)| String::from_utf8(b.to_vec()).unwrap()).collect()
    }

    #[test]
    fn a_grid_finer_than_the_cap_draws_every_kth_cell_and_says_so() {
        let grey = "fill=\"#BEBEBE\"";
        let fine = svgs(2 * MAX_CELLS_PER_AXIS + 1, 2);
        let coarse = svgs(MAX_CELLS_PER_AXIS, 2);
        for (f, c) in fine.iter().zip(&coarse) {
            // 801 values along the first axis: every 3rd drawn, 267 x 2 cells.
            assert_eq!(f.matches(grey).count(), 267 * 2);
            assert!(f.contains("(every 3 x 1 values drawn)"));
            assert_eq!(c.matches(grey).count(), MAX_CELLS_PER_AXIS * 2);
            assert!(!c.contains("values drawn"));
        }
    }
}
