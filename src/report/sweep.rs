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

/// The regime map's heat maps, in the order they are written.
const HEATS: [Heat<'static>; 3] = [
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

/// What the heat maps of a regime map need of its points, gathered one
/// point at a time (in index order): the points on the drawn sub-grid
/// (every k-th value of each axis, see [`MAX_CELLS_PER_AXIS`]) without
/// their section points, and each heat map's range over all points. A map
/// of ten million points keeps at most 400 × 400 of them, a few MB, rather
/// than every point (~115 B each).
#[derive(Debug, Clone)]
pub struct MapCells {
    n2: usize,
    strides: (usize, usize),
    drawn: Vec<SweepPoint>,
    /// (lowest, highest) finite value of each of [`HEATS`].
    ranges: [(f64, f64); 3],
}

impl MapCells {
    /// Nothing gathered yet, for a grid of `n1` × `n2` values.
    pub fn new((n1, n2): (usize, usize)) -> MapCells {
        MapCells {
            n2: n2.max(1),
            strides: (cell_stride(n1), cell_stride(n2)),
            drawn: vec![],
            ranges: [(f64::INFINITY, f64::NEG_INFINITY); 3],
        }
    }

    /// The cells of `points` (all of a map's, or those done), in order.
    pub fn of(points: &[SweepPoint], dims: (usize, usize)) -> MapCells {
        let mut cells = MapCells::new(dims);
        for p in points {
            cells.range(p);
            if cells.is_drawn(p.index) {
                cells.keep(p.clone());
            }
        }
        cells
    }

    /// Gather the next point.
    pub fn add(&mut self, p: SweepPoint) {
        self.range(&p);
        if self.is_drawn(p.index) {
            self.keep(p);
        }
    }

    fn range(&mut self, p: &SweepPoint) {
        for (h, (lo, hi)) in HEATS.iter().zip(&mut self.ranges) {
            let v = (h.f)(&p.section);
            if v.is_finite() {
                (*lo, *hi) = (lo.min(v), hi.max(v));
            }
        }
    }

    fn keep(&mut self, mut p: SweepPoint) {
        p.section.points = Vec::new();
        self.drawn.push(p);
    }

    /// The point `index` is on the drawn sub-grid.
    fn is_drawn(&self, index: usize) -> bool {
        let (i, j) = (index / self.n2, index % self.n2);
        i % self.strides.0 == 0 && j % self.strides.1 == 0
    }
}

/// The regime map's heat maps: `map_avg_velocity.svg`, `map_stick_fraction.svg`
/// and `map_period.svg` (period; grey = no period up to the longest looked
/// for), added to `files`, from `cells` gathered over the grid `values` ×
/// `values2`.
pub fn map_plots(
    files: &mut Files,
    cells: &MapCells,
    (param, param2): (&str, &str),
    (values, values2): (&[f64], &[f64]),
) -> Result<(), OutputError> {
    for (h, &range) in HEATS.iter().zip(&cells.ranges) {
        let svg = plot::svg_text(h.file, (800, 700), |root| {
            heat_map(root, cells, (h, range), (param, param2), (values, values2))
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
    cells: &MapCells,
    (h, (lo, hi)): (&Heat, (f64, f64)),
    (param, param2): (&str, &str),
    (values, values2): (&[f64], &[f64]),
) -> plot::DrawResult {
    let (e1, e2) = (cell_edges(values), cell_edges(values2));
    let (s1, s2) = cells.strides;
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
    chart.draw_series(cells.drawn.iter().map(|p| {
        let (i, j) = (p.index / cells.n2, p.index % cells.n2);
        let v = (h.f)(&p.section);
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
    /// The points finished, in index order (for [`SweepOutput::closing`]
    /// without their section points, `dots` having what is drawn of them,
    /// and of a regime map none: its [`MapCells`] are what is drawn).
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
        self.add_plots(&mut files, &dots, None)?;
        Ok(files)
    }

    /// What a directory whose CSVs were streamed
    /// ([`crate::analysis::sweep_stream::SweepWriter`]) adds at the end:
    /// `manifest.json` and, complete, the plots and `index.html`. `dots`
    /// matters only when [`SweepOutput::draws_bifurcation`], `cells` (the
    /// map's, gathered as its points were written) only for a regime map.
    pub fn closing(
        &self,
        dots: &SectionDots,
        cells: Option<&MapCells>,
    ) -> Result<Files, OutputError> {
        let mut files = Files::new();
        self.add_manifest(&mut files)?;
        self.add_plots(&mut files, dots, cells)?;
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
    fn add_plots(
        &self,
        files: &mut Files,
        dots: &SectionDots,
        cells: Option<&MapCells>,
    ) -> Result<(), OutputError> {
        let m = self.manifest;
        if let (Some(q), Some(grid)) = (&m.param2, self.grid) {
            if m.complete {
                // Without gathered cells, from the points held in full.
                let of_points;
                let cells = match cells {
                    Some(c) => c,
                    None => {
                        of_points = MapCells::of(self.points, (grid.0.len(), grid.1.len()));
                        &of_points
                    }
                };
                map_plots(files, cells, (&m.param, q), grid)?;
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
    use super::{MAX_CELLS_PER_AXIS, MapCells, map_plots};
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
        let cells = MapCells::of(&points, (n1, n2));
        map_plots(&mut files, &cells, ("a", "b"), (&v1, &v2)).unwrap();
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

    /// Gathered one point at a time, a fine map keeps only the cells it
    /// draws, yet its colour scale spans every point's value, drawn or not,
    /// and its figures are those of all points held at once.
    #[test]
    fn gathered_cells_keep_the_drawn_ones_and_the_range_of_all() {
        let (n1, n2) = (2 * MAX_CELLS_PER_AXIS + 1, 2);
        let v1: Vec<f64> = (0..n1).map(|i| i as f64).collect();
        let v2 = [0.0, 1.0];
        let points: Vec<SweepPoint> = (0..n1 * n2)
            .map(|k| {
                let mut section = Section::failed("x");
                // The extremes at indices 2 and 4: i = 1 and 2, which the
                // stride of 3 along the first axis does not draw.
                section.avg_velocity_m_s = match k {
                    2 => -7.0,
                    4 => 9.0,
                    _ => (k % 5) as f64 * 0.1,
                };
                SweepPoint { index: k, value: v1[k / n2], value2: Some(v2[k % n2]), section }
            })
            .collect();
        let mut gathered = MapCells::new((n1, n2));
        for p in &points {
            gathered.add(p.clone());
        }
        assert_eq!(gathered.drawn.len(), 267 * 2);
        assert_eq!(gathered.ranges[0], (-7.0, 9.0));
        let render = |cells: &MapCells| {
            let mut files = Files::new();
            map_plots(&mut files, cells, ("a", "b"), (&v1, &v2)).unwrap();
            files.iter().map(|(n, b)| (n.to_string(), b.to_vec())).collect::<Vec<_>>()
        };
        let svg = render(&gathered);
        let text = String::from_utf8(svg[0].1.clone()).unwrap();
        assert!(text.contains("-7.0000e0 (dark) to 9.0000e0 (yellow)"), "{}", &text[..400]);
        assert!(svg == render(&MapCells::of(&points, (n1, n2))));
    }
}
