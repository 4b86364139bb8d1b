//! Sweep outputs: the files of a sweep or regime map directory (written as
//! one unit through a private temporary directory), bifurcation plots, heat
//! maps, reading a directory back (`--resume`) and merging shards.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use crate::analysis::poincare::{Section, SectionOutcome, SectionPoint};
use crate::analysis::sweep::{
    Manifest, SweepPoint, linspace, map_csv, poincare_csv, sweep_csv_with,
};
use crate::error::OutputError;
use crate::report::plot::{self, Panel, Series};
use crate::study::StudyError;

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> StudyError + '_ {
    move |source| StudyError::Output(OutputError::Io { path: path.to_path_buf(), source })
}

/// `bifurcation.svg` (θ and ẋ section points against the parameter) and
/// `avg_velocity.svg` in `out`.
pub fn sweep_plots(out: &Path, points: &[SweepPoint], param: &str) -> Result<(), OutputError> {
    let name = param.rsplit('.').next().unwrap_or(param);
    let dots = |f: fn(&SectionPoint) -> f64| -> Vec<(f64, f64)> {
        points.iter().flat_map(|p| p.section.points.iter().map(move |q| (p.value, f(q)))).collect()
    };
    let panel = |what: &str, y_label: &str, series: Series<'static>| Panel {
        title: format!("Poincaré section: {what} against {name}"),
        x_label: name,
        y_label: y_label.into(),
        series: vec![series],
        log_y: false,
        dots: true,
    };
    let bif = [
        panel(
            "theta",
            "theta [rad]",
            Series { name: "theta", points: dots(|q| q.theta_rad), color: plot::BLUE_ },
        ),
        panel(
            "capsule velocity",
            "x_dot [m/s]",
            Series { name: "x_dot", points: dots(|q| q.x_dot_m_s), color: plot::ORANGE_ },
        ),
    ];
    let p = out.join("bifurcation.svg");
    plot::panels(&p, &bif, 900)?;
    let vel = [Panel {
        title: format!("average velocity against {name}"),
        x_label: name,
        y_label: "avg velocity [m/s]".into(),
        series: vec![Series {
            name: "avg velocity",
            points: points.iter().map(|p| (p.value, p.section.avg_velocity_m_s)).collect(),
            color: plot::GREEN_,
        }],
        log_y: false,
        dots: false,
    }];
    let p = out.join("avg_velocity.svg");
    plot::panels(&p, &vel, 900)?;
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
/// and `map_period.svg` (period; grey = no period up to the longest looked for).
pub fn map_plots(
    out: &Path,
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
        let path = out.join(h.file);
        heat_map(&path, points, h, (param, param2), (values, values2))
            .map_err(plot::draw_err(&path))?;
    }
    Ok(())
}

fn cell_edges(v: &[f64]) -> Vec<f64> {
    let d = if v.len() > 1 { (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64 } else { 1.0 };
    let d = if d == 0.0 { 1.0 } else { d };
    (0..=v.len()).map(|i| v.first().copied().unwrap_or(0.0) + (i as f64 - 0.5) * d).collect()
}

fn heat_map(
    path: &Path,
    points: &[SweepPoint],
    h: &Heat,
    (param, param2): (&str, &str),
    (values, values2): (&[f64], &[f64]),
) -> plot::DrawResult {
    let (e1, e2) = (cell_edges(values), cell_edges(values2));
    let vals: Vec<f64> = points.iter().map(|p| (h.f)(&p.section)).collect();
    let (lo, hi) = vals
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (x0, x1) = (e1[0].min(e1[e1.len() - 1]), e1[0].max(e1[e1.len() - 1]));
    let (y0, y1) = (e2[0].min(e2[e2.len() - 1]), e2[0].max(e2[e2.len() - 1]));
    let root = SVGBackend::new(path, (800, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let caption = if lo.is_finite() {
        format!("{}: {lo:.4e} (dark) to {hi:.4e} (yellow); grey = none", h.title)
    } else {
        format!("{}: no finite values", h.title)
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc(param).y_desc(param2).disable_mesh().draw()?;
    let n2 = values2.len().max(1);
    chart.draw_series(points.iter().zip(&vals).map(|(p, &v)| {
        let (i, j) = (p.index / n2, p.index % n2);
        let color = if v.is_finite() {
            let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
            ViridisRGB::get_color_normalized(t, 0.0, 1.0)
        } else {
            RGBColor(190, 190, 190)
        };
        Rectangle::new([(e1[i], e2[j]), (e1[i + 1], e2[j + 1])], color.filled())
    }))?;
    root.present()?;
    Ok(())
}

/// Everything a sweep directory holds, computed from its points: the CSVs,
/// `manifest.json`, and (complete runs only) the plots.
pub struct SweepOutput<'a> {
    /// What produced it.
    pub manifest: &'a Manifest,
    /// The points finished, in index order.
    pub points: &'a [SweepPoint],
    /// The map's value grids (None for a 1-D sweep).
    pub grid: Option<(&'a [f64], &'a [f64])>,
}

impl SweepOutput<'_> {
    /// Write every file into `dir` (a fresh staging directory).
    pub fn write(&self, dir: &Path) -> Result<(), StudyError> {
        let m = self.manifest;
        let put = |name: &str, bytes: &[u8]| fs::write(dir.join(name), bytes).map_err(io(dir));
        let json = serde_json::to_vec_pretty(m)
            .map_err(|source| OutputError::Json { path: dir.join("manifest.json"), source })?;
        put("manifest.json", &json)?;
        let sweep = sweep_csv_with(self.points, &m.param, m.param2.as_deref())
            .map_err(OutputError::encode("sweep.csv"))?;
        put("sweep.csv", &sweep)?;
        put(
            "poincare.csv",
            &poincare_csv(self.points).map_err(OutputError::encode("poincare.csv"))?,
        )?;
        if let (Some(q), Some(grid)) = (&m.param2, self.grid) {
            put("map.csv", &map_csv(self.points).map_err(OutputError::encode("map.csv"))?)?;
            if m.complete {
                map_plots(dir, self.points, (&m.param, q), grid)?;
                let figs = [
                    ("average velocity", "map_avg_velocity.svg"),
                    ("stick fraction", "map_stick_fraction.svg"),
                    ("period", "map_period.svg"),
                ];
                let title = format!("capsim regime map: {} × {q} ({})", m.param, m.scene);
                crate::report::html::write_figures_index(dir, &title, &figs, &[])?;
            }
        } else if m.complete {
            sweep_plots(dir, self.points, &m.param)?;
            let figs = [
                ("Poincaré section against the parameter", "bifurcation.svg"),
                ("average velocity", "avg_velocity.svg"),
            ];
            let title = format!("capsim sweep: {} ({})", m.param, m.scene);
            crate::report::html::write_figures_index(dir, &title, &figs, &[])?;
        }
        Ok(())
    }
}

/// A private temporary directory beside `--out`, holding an advisory lock on
/// `--out` (released by the kernel however the process ends), that becomes
/// `--out` (or `--out.partial`) as a whole by [`Staging::commit`].
pub struct Staging {
    tmp: PathBuf,
    _lock: fs::File,
}

/// `--out` with `.partial` appended: where an interrupted run's points go
/// when `--out` already holds a complete result.
pub fn partial_path(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

fn sibling(out: &Path, tag: &str) -> Result<PathBuf, StudyError> {
    let name = out.file_name().ok_or_else(|| {
        StudyError::Input(format!("--out {}: give a directory name", out.display()))
    })?;
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    Ok(parent.join(format!(".{}.{tag}", name.to_string_lossy())))
}

impl Staging {
    /// Check `--out`, take its lock and make the staging directory; nothing
    /// is computed before this succeeds.
    pub fn begin(out: &Path) -> Result<Staging, StudyError> {
        if out.exists() && !out.is_dir() {
            return Err(StudyError::Input(format!(
                "--out {}: is a file; give a directory (it is created if missing)",
                out.display()
            )));
        }
        let lock_path = sibling(out, "lock")?;
        if let Some(parent) = lock_path.parent() {
            fs::create_dir_all(parent).map_err(io(parent))?;
        }
        let lock = fs::File::create(&lock_path).map_err(io(&lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                return Err(StudyError::Input(format!(
                    "--out {}: another capsim process is writing it (lock {}); wait for it or use another --out",
                    out.display(),
                    lock_path.display()
                )));
            }
            Err(fs::TryLockError::Error(e)) => return Err(io(&lock_path)(e)),
        }
        let tmp = sibling(out, &format!("tmp-{}", std::process::id()))?;
        if tmp.exists() {
            fs::remove_dir_all(&tmp).map_err(io(&tmp))?;
        }
        fs::create_dir(&tmp).map_err(io(&tmp))?;
        Ok(Staging { tmp, _lock: lock })
    }

    /// The staging directory to write into.
    pub fn dir(&self) -> &Path {
        &self.tmp
    }

    /// Move the staging directory to `to`, replacing what was there.
    pub fn commit(self, to: &Path) -> Result<(), StudyError> {
        if to.exists() {
            let old = sibling(to, &format!("old-{}", std::process::id()))?;
            if old.exists() {
                fs::remove_dir_all(&old).map_err(io(&old))?;
            }
            fs::rename(to, &old).map_err(io(to))?;
            fs::rename(&self.tmp, to).map_err(io(to))?;
            fs::remove_dir_all(&old).map_err(io(&old))?;
        } else {
            fs::rename(&self.tmp, to).map_err(io(to))?;
        }
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        // After a commit the directory is gone; on an error path it is removed.
        let _ = fs::remove_dir_all(&self.tmp);
    }
}

/// The manifest in `dir`, or None when there is none.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, StudyError> {
    let path = dir.join("manifest.json");
    if !path.exists() {
        return Ok(None);
    }
    let text = fs::read_to_string(&path).map_err(io(&path))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| StudyError::Input(format!("{}: not a capsim manifest: {e}", path.display())))
}

fn bad(path: &Path, line: usize, what: &str) -> StudyError {
    StudyError::Input(format!("{}:{line}: {what}", path.display()))
}

type Columns = BTreeMap<String, usize>;

fn columns(path: &Path, r: &mut csv::Reader<fs::File>) -> Result<Columns, StudyError> {
    let h = r.headers().map_err(|e| bad(path, 1, &e.to_string()))?;
    Ok(h.iter().enumerate().map(|(i, c)| (c.to_string(), i)).collect())
}

fn field<T: std::str::FromStr>(
    path: &Path,
    line: usize,
    cols: &Columns,
    rec: &csv::StringRecord,
    name: &str,
) -> Result<T, StudyError> {
    let text = cols.get(name).and_then(|&i| rec.get(i));
    text.and_then(|t| t.parse().ok())
        .ok_or_else(|| bad(path, line, &format!("column {name}: `{}`", text.unwrap_or(""))))
}

fn read_section_points(dir: &Path) -> Result<BTreeMap<usize, Vec<SectionPoint>>, StudyError> {
    let path = dir.join("poincare.csv");
    let mut r = csv::Reader::from_path(&path).map_err(|e| bad(&path, 0, &e.to_string()))?;
    let cols = columns(&path, &mut r)?;
    let mut by_index: BTreeMap<usize, Vec<SectionPoint>> = BTreeMap::new();
    for (n, rec) in r.records().enumerate() {
        let line = n + 2;
        let rec = rec.map_err(|e| bad(&path, line, &e.to_string()))?;
        let f = |name: &str| field::<f64>(&path, line, &cols, &rec, name);
        let q = SectionPoint {
            k: field(&path, line, &cols, &rec, "k")?,
            t_s: f("t_s")?,
            theta_rad: f("theta_rad")?,
            theta_dot_rad_s: f("theta_dot_rad_s")?,
            x_m: f("x_m")?,
            x_dot_m_s: f("x_dot_m_s")?,
        };
        by_index.entry(field(&path, line, &cols, &rec, "index")?).or_default().push(q);
    }
    Ok(by_index)
}

fn parse_outcome(label: &str, message: &str) -> Option<SectionOutcome> {
    match label {
        "ok" => Some(SectionOutcome::Ok),
        "liftoff" => message
            .strip_prefix("lift-off at t = ")
            .and_then(|t| t.strip_suffix(" s"))
            .and_then(|t| t.parse().ok())
            .map(SectionOutcome::Liftoff),
        "error" => Some(SectionOutcome::Error(message.to_string())),
        _ => None,
    }
}

/// The points of a sweep directory, exactly as written (numbers are written
/// in Rust's shortest round-trip form, so they read back bit for bit).
pub fn read_points(dir: &Path) -> Result<Vec<SweepPoint>, StudyError> {
    let mut sections = read_section_points(dir)?;
    let path = dir.join("sweep.csv");
    let mut r = csv::Reader::from_path(&path).map_err(|e| bad(&path, 0, &e.to_string()))?;
    let cols = columns(&path, &mut r)?;
    let mut out = vec![];
    for (n, rec) in r.records().enumerate() {
        let line = n + 2;
        let rec = rec.map_err(|e| bad(&path, line, &e.to_string()))?;
        let f = |name: &str| field::<f64>(&path, line, &cols, &rec, name);
        let text = |name: &str| cols.get(name).and_then(|&i| rec.get(i)).unwrap_or("");
        let index: usize = field(&path, line, &cols, &rec, "index")?;
        let outcome = parse_outcome(text("outcome"), text("message"))
            .ok_or_else(|| bad(&path, line, &format!("outcome `{}`", text("outcome"))))?;
        let period = match text("period") {
            "none" => None,
            _ => Some(field(&path, line, &cols, &rec, "period")?),
        };
        let value2 = match text("value2") {
            "" => None,
            _ => Some(f("value2")?),
        };
        let section = Section {
            outcome,
            points: sections.remove(&index).unwrap_or_default(),
            period,
            avg_velocity_m_s: f("avg_velocity_m_s")?,
            stick_fraction: f("stick_fraction")?,
            stick_phases_per_period: f("stick_phases_per_period")?,
            min_normal_force_n: f("min_normal_force_n")?,
            transient_periods: field(&path, line, &cols, &rec, "transient_periods")?,
        };
        let n_points: usize = field(&path, line, &cols, &rec, "n_points")?;
        if n_points != section.points.len() {
            return Err(bad(&path, line, "n_points disagrees with poincare.csv"));
        }
        out.push(SweepPoint { index, value: f("value")?, value2, section });
    }
    Ok(out)
}

/// The value grids a manifest describes (the second empty for a sweep).
pub fn manifest_grid(m: &Manifest) -> (Vec<f64>, Vec<f64>) {
    let v2 = match (m.range2, m.steps2) {
        (Some([a, b]), Some(n)) => linspace(a, b, n),
        _ => vec![],
    };
    (linspace(m.range[0], m.range[1], m.steps), v2)
}

/// What `merge_shards` joined.
#[derive(Debug, Clone)]
pub struct Merged {
    /// Shards joined.
    pub shards: usize,
    /// Points in the result.
    pub points: usize,
    /// Points of the full sweep missing from the result (`--allow-gaps`).
    pub missing: usize,
}

/// The manifests of `dirs`, checked to be distinct shards of one sweep.
fn shard_manifests(dirs: &[PathBuf]) -> Result<Vec<(PathBuf, Manifest)>, StudyError> {
    let input = |m: String| StudyError::Input(format!("sweep merge: {m}"));
    let mut manifests: Vec<(PathBuf, Manifest)> = vec![];
    for d in dirs {
        let m = read_manifest(d)?.ok_or_else(|| {
            input(format!("{}: no manifest.json (not a shard written by this capsim)", d.display()))
        })?;
        if let Some((d0, m0)) = manifests.first()
            && let Some(why) = m0.mismatch(&m, false)
        {
            return Err(input(format!(
                "{} and {} are not shards of one sweep ({why})",
                d0.display(),
                d.display()
            )));
        }
        if let Some((dj, _)) = manifests.iter().find(|(_, mj)| mj.shard == m.shard) {
            return Err(input(format!(
                "{} and {} are both shard {}/{}",
                dj.display(),
                d.display(),
                m.shard[0],
                m.shard[1]
            )));
        }
        manifests.push((d.clone(), m));
    }
    Ok(manifests)
}

/// Join shard directories of one sweep into `out`: every shard must carry a
/// manifest of the same sweep, each shard 0..N exactly once and complete,
/// unless `allow_gaps`. Nothing is written on error.
pub fn merge_shards(dirs: &[PathBuf], out: &Path, allow_gaps: bool) -> Result<Merged, StudyError> {
    let input = |m: String| StudyError::Input(format!("sweep merge: {m}"));
    if dirs.is_empty() {
        return Err(input("give the shard directories".into()));
    }
    if out.exists() && !out.is_dir() {
        return Err(input(format!("--out {}: is a file; give a directory", out.display())));
    }
    let manifests = shard_manifests(dirs)?;
    let m0 = manifests[0].1.clone();
    let n = m0.shard[1];
    let missing: Vec<String> = (0..n)
        .filter(|i| !manifests.iter().any(|(_, m)| m.shard[0] == *i))
        .map(|i| format!("{i}/{n}"))
        .collect();
    let incomplete: Vec<String> = manifests
        .iter()
        .filter(|(_, m)| !m.complete)
        .map(|(d, m)| {
            format!("{} ({} of {} points)", d.display(), m.done, m.points[1] - m.points[0])
        })
        .collect();
    if !allow_gaps && !missing.is_empty() {
        return Err(input(format!(
            "missing shard(s) {} (or pass --allow-gaps)",
            missing.join(", ")
        )));
    }
    if !allow_gaps && !incomplete.is_empty() {
        return Err(input(format!(
            "incomplete shard(s): {} (finish them with --resume, or pass --allow-gaps)",
            incomplete.join(", ")
        )));
    }
    let mut points: Vec<SweepPoint> = vec![];
    for (d, m) in &manifests {
        let pts = read_points(d)?;
        if let Some(p) = pts.iter().find(|p| p.index < m.points[0] || p.index >= m.points[1]) {
            return Err(input(format!(
                "{}: point {} is outside its shard's {}..{}",
                d.display(),
                p.index,
                m.points[0],
                m.points[1]
            )));
        }
        points.extend(pts);
    }
    points.sort_by_key(|p| p.index);
    if let Some(w) = points.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(input(format!("index {} appears twice", w[0].index)));
    }
    let total = m0.steps * m0.steps2.unwrap_or(1);
    let merged = Manifest {
        shard: [0, 1],
        points: [0, total],
        done: points.len(),
        complete: points.len() == total,
        ..m0.clone()
    };
    let (v1, v2) = manifest_grid(&merged);
    let out_grid = merged.param2.as_ref().map(|_| (v1.as_slice(), v2.as_slice()));
    let staging = Staging::begin(out)?;
    SweepOutput { manifest: &merged, points: &points, grid: out_grid }.write(staging.dir())?;
    staging.commit(out)?;
    Ok(Merged { shards: manifests.len(), points: points.len(), missing: total - points.len() })
}
