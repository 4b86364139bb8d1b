//! Sweep outputs beyond the CSVs: bifurcation plots, and merging shards.

use std::path::{Path, PathBuf};

use crate::analysis::sweep::SweepPoint;
use crate::report::plot::{self, Panel, Series};
use crate::trace::csv::write_atomic;

pub type ReportError = Box<dyn std::error::Error + Send + Sync>;

/// `bifurcation.svg` (θ and ẋ section points against the parameter) and
/// `avg_velocity.svg` in `out`.
pub fn sweep_plots(out: &Path, points: &[SweepPoint], param: &str) -> Result<(), ReportError> {
    let name = param.rsplit('.').next().unwrap_or(param);
    let dots = |f: fn(&crate::analysis::poincare::SectionPoint) -> f64| -> Vec<(f64, f64)> {
        points.iter().flat_map(|p| p.section.points.iter().map(move |q| (p.value, f(q)))).collect()
    };
    let bif = [
        Panel {
            title: format!("Poincaré section: theta against {name}"),
            x_label: name,
            y_label: "theta [rad]".into(),
            series: vec![Series {
                name: "theta",
                points: dots(|q| q.theta_rad),
                color: plot::BLUE_,
            }],
            log_y: false,
            dots: true,
        },
        Panel {
            title: format!("Poincaré section: capsule velocity against {name}"),
            x_label: name,
            y_label: "x_dot [m/s]".into(),
            series: vec![Series {
                name: "x_dot",
                points: dots(|q| q.x_dot_m_s),
                color: plot::ORANGE_,
            }],
            log_y: false,
            dots: true,
        },
    ];
    let p = out.join("bifurcation.svg");
    plot::panels(&p, &bif, 900).map_err(|e| format!("{}: {e}", p.display()))?;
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
    plot::panels(&p, &vel, 900).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(())
}

/// Concatenate shards, ordered by index; refuse duplicates.
pub fn merge_shards(dirs: &[PathBuf], out: &Path) -> Result<(), ReportError> {
    if dirs.is_empty() {
        return Err("sweep merge: give the shard directories".into());
    }
    for file in ["sweep.csv", "poincare.csv"] {
        let mut header: Option<csv::StringRecord> = None;
        let mut rows: Vec<(usize, usize, csv::StringRecord)> = vec![];
        for (d, dir) in dirs.iter().enumerate() {
            let path = dir.join(file);
            let mut r = csv::Reader::from_path(&path)
                .map_err(|e| format!("reading {}: {e}", path.display()))?;
            let h = r.headers()?.clone();
            if header.as_ref().is_some_and(|x| *x != h) {
                return Err(
                    format!("{}: columns differ from the other shards", path.display()).into()
                );
            }
            header = Some(h);
            for (line, rec) in r.records().enumerate() {
                let rec = rec?;
                let idx: usize = rec
                    .get(0)
                    .unwrap_or("")
                    .parse()
                    .map_err(|_| format!("{}: bad index", path.display()))?;
                rows.push((idx, d * 1_000_000_000 + line, rec));
            }
        }
        rows.sort_by_key(|r| (r.0, r.1));
        if file == "sweep.csv"
            && let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0)
        {
            return Err(format!("sweep merge: index {} appears in two shards", w[0].0).into());
        }
        let mut w = csv::Writer::from_writer(vec![]);
        if let Some(h) = &header {
            w.write_record(h)?;
        }
        for (_, _, rec) in &rows {
            w.write_record(rec)?;
        }
        std::fs::create_dir_all(out)?;
        write_atomic(&out.join(file), &w.into_inner().map_err(|e| e.into_error())?)?;
    }
    Ok(())
}
