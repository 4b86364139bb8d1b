//! A sweep directory's CSVs written as its points finish: each point's rows
//! go to `sweep.csv`, `poincare.csv` (and `map.csv`) in the staging
//! directory in index order, and the point comes back without its section
//! points, for the caller to keep what the closing plots, `--locate` and
//! the summary line need (a regime map: only the cells its heat maps draw,
//! `report::sweep::MapCells`). The bifurcation diagram's dots are read back
//! from `poincare.csv` at the end, only the ones it draws.

use std::fs;
use std::path::{Path, PathBuf};

use crate::analysis::sweep::{
    MAP_COLUMNS, Manifest, SweepPoint, map_row, poincare_header, poincare_rows, sweep_header,
    sweep_row,
};
use crate::error::OutputError;
use crate::study::StudyError;

/// One CSV file of the staging directory, written row by row.
struct CsvFile {
    path: PathBuf,
    w: csv::Writer<fs::File>,
}

/// A CSV error as an output error naming the file (I/O errors as
/// [`OutputError::Io`]).
fn csv_err(path: &Path, e: csv::Error) -> StudyError {
    let path = path.to_path_buf();
    if !e.is_io_error() {
        return StudyError::Output(OutputError::Csv { path, source: e });
    }
    StudyError::Output(match e.into_kind() {
        csv::ErrorKind::Io(source) => OutputError::Io { path, source },
        kind => {
            OutputError::Encode { what: path.display().to_string(), message: format!("{kind:?}") }
        }
    })
}

impl CsvFile {
    fn create(path: PathBuf) -> Result<CsvFile, StudyError> {
        let file = fs::File::create(&path)
            .map_err(|source| OutputError::Io { path: path.clone(), source })?;
        // csv's own buffer (8 KiB) is all the buffering a row needs.
        let w = csv::Writer::from_writer(file);
        Ok(CsvFile { path, w })
    }

    fn row<I, T>(&mut self, rec: I) -> Result<(), StudyError>
    where
        I: IntoIterator<Item = T>,
        T: AsRef<[u8]>,
    {
        self.w.write_record(rec).map_err(|e| csv_err(&self.path, e))
    }

    /// Flush and sync (unless `--no-fsync`): the file is whole on disk
    /// before the directory is committed.
    fn finish(self) -> Result<(), StudyError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| StudyError::Output(OutputError::Io { path, source })
        };
        let file = self.w.into_inner().map_err(|e| io(&self.path)(e.into_error()))?;
        crate::trace::sync::data(&file).map_err(io(&self.path))
    }
}

/// Writes a sweep directory's CSVs point by point (in index order, which
/// the caller keeps), byte for byte as [`crate::analysis::sweep::sweep_csv_with`],
/// [`crate::analysis::sweep::poincare_csv`] and
/// [`crate::analysis::sweep::map_csv`] write them from all points at once.
pub struct SweepWriter {
    param: String,
    param2: Option<String>,
    sweep: CsvFile,
    poincare: CsvFile,
    /// Whether `poincare.csv` has a `value2` column, once its header is
    /// written (at the first point: the points of one sweep agree).
    poincare_map: Option<bool>,
    map: Option<CsvFile>,
    written: Written,
}

/// What a [`SweepWriter`] wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Written {
    /// Points (rows of sweep.csv), header aside.
    pub points: usize,
    /// Of those, the ones whose outcome is `ok`.
    pub ok: usize,
    /// Rows of `poincare.csv` (section points), header aside.
    pub section_rows: usize,
}

impl SweepWriter {
    /// Create the CSVs of the sweep `m` describes in `dir` (the staging
    /// directory), `map.csv` when `map` (a regime map's grid is given).
    pub fn create(dir: &Path, m: &Manifest, map: bool) -> Result<SweepWriter, StudyError> {
        let mut sweep = CsvFile::create(dir.join("sweep.csv"))?;
        sweep.row(sweep_header(m.param2.as_deref()))?;
        let poincare = CsvFile::create(dir.join("poincare.csv"))?;
        let map = match map && m.param2.is_some() {
            true => {
                let mut f = CsvFile::create(dir.join("map.csv"))?;
                f.row(MAP_COLUMNS)?;
                Some(f)
            }
            false => None,
        };
        Ok(SweepWriter {
            param: m.param.clone(),
            param2: m.param2.clone(),
            sweep,
            poincare,
            poincare_map: None,
            map,
            written: Written::default(),
        })
    }

    /// Append the rows of the next point (by index); the point back without
    /// its section points (`n_points` of sweep.csv counted them).
    pub fn push(&mut self, mut p: SweepPoint) -> Result<SweepPoint, StudyError> {
        self.sweep.row(sweep_row(&p, &self.param, self.param2.as_deref()))?;
        if let Some(f) = &mut self.map {
            f.row(map_row(&p))?;
        }
        let map = match self.poincare_map {
            Some(map) => map,
            None => {
                let map = p.value2.is_some();
                self.poincare.row(poincare_header(map))?;
                self.poincare_map = Some(map);
                map
            }
        };
        for rec in poincare_rows(&p, map) {
            self.poincare.row(rec)?;
        }
        self.written.points += 1;
        self.written.ok += usize::from(p.section.outcome.label() == "ok");
        self.written.section_rows += p.section.points.len();
        p.section.points = Vec::new();
        Ok(p)
    }

    /// Finish the files (flushed and synced).
    pub fn finish(mut self) -> Result<Written, StudyError> {
        if self.poincare_map.is_none() {
            self.poincare.row(poincare_header(false))?;
        }
        self.sweep.finish()?;
        self.poincare.finish()?;
        if let Some(f) = self.map {
            f.finish()?;
        }
        Ok(self.written)
    }
}

/// The dots of a bifurcation diagram: (value, θ) and (value, ẋ) of every
/// `stride`-th section point in the order of `poincare.csv`.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct SectionDots {
    /// (value, theta_rad).
    pub theta: Vec<(f64, f64)>,
    /// (value, x_dot_m_s).
    pub x_dot: Vec<(f64, f64)>,
}

impl SectionDots {
    /// From points held in memory with their section points.
    pub fn of(points: &[SweepPoint], stride: usize) -> SectionDots {
        let all = points.iter().flat_map(|p| p.section.points.iter().map(move |q| (p.value, q)));
        let (theta, x_dot) =
            all.step_by(stride.max(1)).map(|(v, q)| ((v, q.theta_rad), (v, q.x_dot_m_s))).unzip();
        SectionDots { theta, x_dot }
    }

    /// Read back from `dir/poincare.csv` (numbers are written in Rust's
    /// shortest round-trip form, so they read back bit for bit).
    pub fn read(dir: &Path, stride: usize) -> Result<SectionDots, StudyError> {
        let path = dir.join("poincare.csv");
        let bad = |line: usize, what: &str| {
            StudyError::Input(format!("{}:{line}: {what}", path.display()))
        };
        let mut r = csv::Reader::from_path(&path).map_err(|e| csv_err(&path, e))?;
        let h = r.headers().map_err(|e| bad(1, &e.to_string()))?.clone();
        let col = |name: &str| {
            h.iter().position(|c| c == name).ok_or_else(|| bad(1, &format!("no column {name}")))
        };
        let (v, th, xd) = (col("value")?, col("theta_rad")?, col("x_dot_m_s")?);
        let mut dots = SectionDots::default();
        let mut rec = csv::StringRecord::new();
        let mut n = 0;
        while r.read_record(&mut rec).map_err(|e| bad(n + 2, &e.to_string()))? {
            if n % stride.max(1) == 0 {
                let f = |i: usize| -> Result<f64, StudyError> {
                    let t = rec.get(i).unwrap_or("");
                    t.parse().map_err(|_| bad(n + 2, &format!("`{t}` is not a number")))
                };
                let x = f(v)?;
                dots.theta.push((x, f(th)?));
                dots.x_dot.push((x, f(xd)?));
            }
            n += 1;
        }
        Ok(dots)
    }
}
