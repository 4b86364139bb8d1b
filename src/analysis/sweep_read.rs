//! A sweep directory's points read back (for `--resume` and `sweep merge`)
//! one at a time, in index order, from its `sweep.csv` and `poincare.csv`:
//! memory does not grow with the points read. Both files are written in
//! index order (every capsim version sorted its points before writing
//! them); a directory whose rows are not (edited by hand) is read as a
//! whole instead, as before, with the same result.
//!
//! Points are checked in a first pass that keeps only their indices
//! ([`check_earlier`], [`CheckedPoints`]) and read again while the result is
//! written ([`PointStream`]).

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use crate::analysis::poincare::{Section, SectionOutcome, SectionPoint};
use crate::analysis::sweep::{Manifest, SweepPoint, linspace};
use crate::study::StudyError;

/// `path`, opened if it is a regular file (a FIFO would block the read
/// forever, `/dev/zero` fill memory): bad input otherwise.
pub(crate) fn open_regular(path: &Path) -> Result<fs::File, StudyError> {
    match fs::metadata(path) {
        Ok(m) if m.is_file() => fs::File::open(path).map_err(|source| {
            StudyError::Output(crate::error::OutputError::Io { path: path.to_path_buf(), source })
        }),
        Ok(_) => Err(StudyError::Input(format!(
            "{}: not a regular file (a directory, FIFO or device); a sweep directory holds the files capsim wrote",
            path.display()
        ))),
        Err(e) => Err(StudyError::Input(format!(
            "{}: {e}; a sweep directory holds manifest.json, sweep.csv and poincare.csv",
            path.display()
        ))),
    }
}

fn bad(path: &Path, line: usize, what: &str) -> StudyError {
    StudyError::Input(format!("{}:{line}: {what}", path.display()))
}

type Columns = BTreeMap<String, usize>;

/// A CSV file of a sweep directory, opened (a regular file only), its
/// header read.
struct Rows {
    path: PathBuf,
    r: csv::Reader<fs::File>,
    cols: Columns,
    rec: csv::StringRecord,
    /// The line of `rec` (the header is line 1).
    line: usize,
    end: bool,
}

impl Rows {
    fn open(path: PathBuf) -> Result<Rows, StudyError> {
        let mut r = csv::Reader::from_reader(open_regular(&path)?);
        let h = r.headers().map_err(|e| bad(&path, 1, &e.to_string()))?;
        let cols = h.iter().enumerate().map(|(i, c)| (c.to_string(), i)).collect();
        Ok(Rows { path, r, cols, rec: csv::StringRecord::new(), line: 1, end: false })
    }

    /// Read the next record into `rec`: false at the end of the file.
    fn next(&mut self) -> Result<bool, StudyError> {
        if self.end {
            return Ok(false);
        }
        self.line += 1;
        let more = self.r.read_record(&mut self.rec).map_err(|e| {
            self.end = true;
            bad(&self.path, self.line, &e.to_string())
        })?;
        self.end = !more;
        Ok(more)
    }

    fn field<T: std::str::FromStr>(&self, name: &str) -> Result<T, StudyError> {
        // A renamed or missing column is the header's fault (line 1), not
        // the row's (it was blamed on line 2 as an empty value).
        let Some(&i) = self.cols.get(name) else {
            return Err(bad(
                &self.path,
                1,
                &format!("the header has no column `{name}`; restore the header capsim wrote"),
            ));
        };
        let text = self.rec.get(i);
        text.and_then(|t| t.parse().ok()).ok_or_else(|| {
            let kind = match std::any::type_name::<T>() {
                "f64" => "a number",
                _ => "a whole number",
            };
            let got = text.unwrap_or("");
            bad(&self.path, self.line, &format!("column {name}: `{got}` is not {kind}"))
        })
    }

    fn text(&self, name: &str) -> &str {
        self.cols.get(name).and_then(|&i| self.rec.get(i)).unwrap_or("")
    }

    fn bad(&self, what: &str) -> StudyError {
        bad(&self.path, self.line, what)
    }
}

/// The current row of `poincare.csv`: its point's index and the section
/// point.
fn section_row(r: &Rows) -> Result<(usize, SectionPoint), StudyError> {
    let f = |name: &str| r.field::<f64>(name);
    let q = SectionPoint {
        k: r.field("k")?,
        t_s: f("t_s")?,
        theta_rad: f("theta_rad")?,
        theta_dot_rad_s: f("theta_dot_rad_s")?,
        x_m: f("x_m")?,
        x_dot_m_s: f("x_dot_m_s")?,
    };
    Ok((r.field("index")?, q))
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

/// The current row of `sweep.csv` (its `index` already read), with the
/// section points `poincare.csv` holds for it.
fn sweep_row(r: &Rows, index: usize, points: Vec<SectionPoint>) -> Result<SweepPoint, StudyError> {
    let f = |name: &str| r.field::<f64>(name);
    let outcome = parse_outcome(r.text("outcome"), r.text("message")).ok_or_else(|| {
        r.bad(&format!(
            "outcome `{}`: must be ok, liftoff (with the message `lift-off at t = T s`) or error",
            r.text("outcome")
        ))
    })?;
    let period = match r.text("period") {
        "none" => None,
        _ => Some(r.field("period")?),
    };
    let value2 = match r.text("value2") {
        "" => None,
        _ => Some(f("value2")?),
    };
    let section = Section {
        outcome,
        points,
        period,
        avg_velocity_m_s: f("avg_velocity_m_s")?,
        stick_fraction: f("stick_fraction")?,
        stick_phases_per_period: f("stick_phases_per_period")?,
        min_normal_force_n: f("min_normal_force_n")?,
        transient_periods: r.field("transient_periods")?,
    };
    let n_points: usize = r.field("n_points")?;
    if n_points != section.points.len() {
        return Err(r.bad("n_points disagrees with poincare.csv"));
    }
    Ok(SweepPoint { index, value: f("value")?, value2, section })
}

/// Why a [`PointReader`] stopped.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// A row whose index is below the one before: the files were not
    /// written by capsim in one go (edited by hand). [`read_points`] reads
    /// such a directory as a whole.
    #[error("{0}")]
    Unsorted(StudyError),
    /// A file that cannot be read or a row that does not parse (the file
    /// and line named).
    #[error("{0}")]
    Bad(StudyError),
}

impl From<StudyError> for ReadError {
    fn from(e: StudyError) -> ReadError {
        ReadError::Bad(e)
    }
}

impl From<ReadError> for StudyError {
    fn from(e: ReadError) -> StudyError {
        match e {
            ReadError::Unsorted(e) | ReadError::Bad(e) => e,
        }
    }
}

/// `poincare.csv` read ahead of `sweep.csv`: the rows of one point at a
/// time, their order checked.
struct Sections {
    rows: Rows,
    ahead: Option<(usize, SectionPoint)>,
    last: Option<usize>,
}

impl Sections {
    fn next(&mut self) -> Result<Option<(usize, SectionPoint)>, ReadError> {
        if let Some(a) = self.ahead.take() {
            return Ok(Some(a));
        }
        if !self.rows.next()? {
            return Ok(None);
        }
        let (i, q) = section_row(&self.rows)?;
        if let Some(j) = self.last.filter(|&j| i < j) {
            return Err(ReadError::Unsorted(
                self.rows.bad(&format!("index {i} after index {j}: not in index order")),
            ));
        }
        self.last = Some(i);
        Ok(Some((i, q)))
    }

    /// The section points of `index`; rows of lower indices before them
    /// are skipped (no row of sweep.csv takes them, as in a whole read).
    fn of(&mut self, index: usize) -> Result<Vec<SectionPoint>, ReadError> {
        let mut points = vec![];
        while let Some((i, q)) = self.next()? {
            if i > index {
                self.ahead = Some((i, q));
                break;
            }
            if i == index {
                points.push(q);
            }
        }
        Ok(points)
    }

    /// Read the rest, which must parse (as a whole read parses them all).
    fn drain(&mut self) -> Result<(), ReadError> {
        while self.next()?.is_some() {}
        Ok(())
    }
}

/// The points of a sweep directory one at a time in index order, exactly
/// as [`read_points`] returns them (numbers are written in Rust's shortest
/// round-trip form, so they read back bit for bit), and failing with the
/// same error: one of `poincare.csv`'s rows before one of `sweep.csv`'s.
/// Rows out of index order stop it with [`ReadError::Unsorted`].
pub struct PointReader {
    sections: Sections,
    sweep: Rows,
    last: Option<usize>,
    done: bool,
}

impl PointReader {
    /// Open `dir/poincare.csv` and `dir/sweep.csv`.
    pub fn open(dir: &Path) -> Result<PointReader, ReadError> {
        let rows = Rows::open(dir.join("poincare.csv"))?;
        let mut sections = Sections { rows, ahead: None, last: None };
        let sweep = match Rows::open(dir.join("sweep.csv")) {
            Ok(r) => r,
            Err(e) => return Err(sections.drain().err().unwrap_or(ReadError::Bad(e))),
        };
        Ok(PointReader { sections, sweep, last: None, done: false })
    }

    /// An error of `sweep.csv`, unless one of `poincare.csv`'s rows after
    /// it fails too (a whole read parses poincare.csv first).
    fn sweep_fault(&mut self, e: StudyError) -> ReadError {
        self.sections.drain().err().unwrap_or(ReadError::Bad(e))
    }

    fn read(&mut self) -> Result<Option<SweepPoint>, ReadError> {
        match self.sweep.next() {
            Ok(true) => {}
            Ok(false) => {
                self.sections.drain()?;
                return Ok(None);
            }
            Err(e) => return Err(self.sweep_fault(e)),
        }
        let index: usize = match self.sweep.field("index") {
            Ok(i) => i,
            Err(e) => return Err(self.sweep_fault(e)),
        };
        if let Some(j) = self.last.filter(|&j| index < j) {
            return Err(ReadError::Unsorted(
                self.sweep.bad(&format!("index {index} after index {j}: not in index order")),
            ));
        }
        self.last = Some(index);
        let points = self.sections.of(index)?;
        sweep_row(&self.sweep, index, points).map(Some).map_err(|e| self.sweep_fault(e))
    }
}

impl Iterator for PointReader {
    type Item = Result<SweepPoint, ReadError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let r = self.read();
        self.done = !matches!(r, Ok(Some(_)));
        r.transpose()
    }
}

/// The points of a sweep directory, exactly as written (numbers are written
/// in Rust's shortest round-trip form, so they read back bit for bit), in
/// the order of `sweep.csv`.
pub fn read_points(dir: &Path) -> Result<Vec<SweepPoint>, StudyError> {
    let read = PointReader::open(dir).and_then(|r| r.collect::<Result<Vec<_>, _>>());
    match read {
        Err(ReadError::Unsorted(_)) => read_points_any_order(dir),
        r => Ok(r?),
    }
}

/// [`read_points`] for rows in any order: every section point held in
/// memory, grouped by index, before `sweep.csv` is read.
pub fn read_points_any_order(dir: &Path) -> Result<Vec<SweepPoint>, StudyError> {
    let mut poincare = Rows::open(dir.join("poincare.csv"))?;
    let mut sections: BTreeMap<usize, Vec<SectionPoint>> = BTreeMap::new();
    while poincare.next()? {
        let (i, q) = section_row(&poincare)?;
        sections.entry(i).or_default().push(q);
    }
    let mut sweep = Rows::open(dir.join("sweep.csv"))?;
    let mut out = vec![];
    while sweep.next()? {
        let index = sweep.field("index")?;
        out.push(sweep_row(&sweep, index, sections.remove(&index).unwrap_or_default())?);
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

/// The check of [`check_points`], one point at a time.
struct PointCheck {
    dir: PathBuf,
    v1: Vec<f64>,
    v2: Vec<f64>,
}

impl PointCheck {
    fn new(dir: &Path, m: &Manifest) -> PointCheck {
        let (v1, v2) = manifest_grid(m);
        PointCheck { dir: dir.to_path_buf(), v1, v2 }
    }

    fn point(&self, p: &SweepPoint) -> Result<(), StudyError> {
        let n2 = self.v2.len().max(1);
        let wrong = |what: &str| {
            StudyError::Input(format!(
                "{}: sweep.csv's row of index {}: {what}; the files were changed by hand: run the shard again",
                self.dir.display(),
                p.index
            ))
        };
        let want = self.v1.get(p.index / n2).copied();
        let want2 = if self.v2.is_empty() { None } else { Some(self.v2[p.index % n2]) };
        if want.map(f64::to_bits) != Some(p.value.to_bits())
            || want2.map(f64::to_bits) != p.value2.map(f64::to_bits)
        {
            return Err(wrong("its value is not the manifest's grid value for that index"));
        }
        let s = &p.section;
        let figures =
            [s.avg_velocity_m_s, s.stick_fraction, s.stick_phases_per_period, s.min_normal_force_n];
        let section_finite = s.points.iter().all(|q| {
            [q.t_s, q.theta_rad, q.theta_dot_rad_s, q.x_m, q.x_dot_m_s]
                .iter()
                .all(|x| x.is_finite())
        });
        if s.outcome == SectionOutcome::Ok
            && !(figures.iter().all(|x| x.is_finite()) && section_finite)
        {
            return Err(wrong("an `ok` row with a number that is not finite"));
        }
        // What no run gives: a fraction of time outside [0, 1], a negative
        // count, a period of 0.
        // (A rounding above 1 is a run's: a window all but a vanishing slip
        // phase in stick sums its phases to 1 + 2e-16.)
        if !(0.0..=1.0 + 1e-9).contains(&s.stick_fraction) && s.stick_fraction.is_finite() {
            return Err(wrong(&format!("stick_fraction {}, outside 0..1", s.stick_fraction)));
        }
        if s.stick_phases_per_period < 0.0 {
            return Err(wrong(&format!(
                "stick_phases_per_period {}, below 0",
                s.stick_phases_per_period
            )));
        }
        if s.period == Some(0) {
            return Err(wrong("period 0 (a period is 1 forcing period or more)"));
        }
        Ok(())
    }
}

/// The points read back from `dir` must be the ones its manifest `m`
/// describes: each value (and value2) that of its index on the manifest's
/// grid, bit for bit, and an `ok` row's figures finite. A file edited by
/// hand is refused rather than merged into a result that says complete.
pub fn check_points(dir: &Path, m: &Manifest, pts: &[SweepPoint]) -> Result<(), StudyError> {
    let check = PointCheck::new(dir, m);
    pts.iter().try_for_each(|p| check.point(p))
}

/// A first pass over a sweep directory's points.
pub(crate) struct Scan {
    /// Their indices, in the order of `sweep.csv`.
    pub indices: Vec<usize>,
    /// The first point [`check_points`] refuses.
    pub wrong: Option<StudyError>,
    /// The points, when the rows are not in index order (see [`ReadError::Unsorted`]).
    memory: Option<Vec<SweepPoint>>,
}

/// Read `dir`'s points once, keeping only their indices: any error
/// [`read_points`] meets is returned, the first point [`check_points`]
/// refuses kept in [`Scan::wrong`].
pub(crate) fn scan(dir: &Path, m: &Manifest) -> Result<Scan, StudyError> {
    let check = PointCheck::new(dir, m);
    let (mut indices, mut wrong) = (vec![], None);
    let reader = match PointReader::open(dir) {
        Ok(r) => r,
        Err(ReadError::Unsorted(_)) => return scan_in_memory(dir, m),
        Err(ReadError::Bad(e)) => return Err(e),
    };
    for p in reader {
        match p {
            Ok(p) => {
                if wrong.is_none() {
                    wrong = check.point(&p).err();
                }
                indices.push(p.index);
            }
            Err(ReadError::Unsorted(_)) => return scan_in_memory(dir, m),
            Err(ReadError::Bad(e)) => return Err(e),
        }
    }
    Ok(Scan { indices, wrong, memory: None })
}

/// Rows out of index order (not as capsim writes them): the points are
/// read as a whole and held, as before streaming.
fn scan_in_memory(dir: &Path, m: &Manifest) -> Result<Scan, StudyError> {
    let pts = read_points_any_order(dir)?;
    let wrong = check_points(dir, m, &pts).err();
    Ok(Scan { indices: pts.iter().map(|p| p.index).collect(), wrong, memory: Some(pts) })
}

/// Where a part of [`CheckedPoints`] is read from.
enum Part {
    /// A directory read again, its `n` points checked again.
    Files { dir: PathBuf, manifest: Box<Manifest>, n: usize },
    /// Points held (rows that were out of index order), sorted.
    Memory(Vec<SweepPoint>),
}

/// Points of sweep directories, checked by a first pass, to be read again
/// in index order by [`CheckedPoints::stream`]; only their indices are held
/// (and the points of a directory whose rows are out of index order).
#[derive(Default)]
pub struct CheckedPoints {
    /// The indices, in the order the stream yields them (ascending).
    indices: Vec<usize>,
    parts: Vec<Part>,
}

impl CheckedPoints {
    /// The scanned points of `dir` (its manifest `m`), sorted by index.
    pub(crate) fn of_scan(dir: &Path, m: &Manifest, s: Scan) -> CheckedPoints {
        match s.memory {
            None => CheckedPoints {
                // Non-decreasing: the reader stops at a row that is not.
                parts: vec![Part::Files {
                    dir: dir.to_path_buf(),
                    manifest: Box::new(m.clone()),
                    n: s.indices.len(),
                }],
                indices: s.indices,
            },
            Some(mut pts) => {
                pts.sort_by_key(|p| p.index);
                CheckedPoints {
                    indices: pts.iter().map(|p| p.index).collect(),
                    parts: vec![Part::Memory(pts)],
                }
            }
        }
    }

    /// `self`'s points followed by `next`'s.
    pub(crate) fn then(mut self, next: CheckedPoints) -> CheckedPoints {
        self.indices.extend(next.indices);
        self.parts.extend(next.parts);
        self
    }

    /// The indices in stream order.
    pub fn indices(&self) -> &[usize] {
        &self.indices
    }

    /// How many points.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Whether `index` is among the points.
    pub fn contains(&self, index: usize) -> bool {
        self.indices.binary_search(&index).is_ok()
    }

    /// Whether the stream yields ascending indices (no index twice).
    pub(crate) fn strictly_ascending(&self) -> bool {
        self.indices.windows(2).all(|w| w[0] < w[1])
    }

    /// The same points, all read into memory and sorted by index.
    pub(crate) fn into_memory(self) -> Result<CheckedPoints, StudyError> {
        let mut pts = vec![];
        for part in self.parts {
            match part {
                Part::Files { dir, .. } => pts.extend(read_points(&dir)?),
                Part::Memory(p) => pts.extend(p),
            }
        }
        pts.sort_by_key(|p| p.index);
        Ok(CheckedPoints {
            indices: pts.iter().map(|p| p.index).collect(),
            parts: vec![Part::Memory(pts)],
        })
    }

    /// Read the points again, one at a time in index order.
    pub fn stream(self) -> PointStream {
        PointStream {
            indices: self.indices,
            at: 0,
            parts: self.parts.into_iter(),
            current: None,
            ahead: None,
        }
    }
}

/// The points of a sweep directory an earlier run of the sweep `m`
/// describes left in `dir`, read once and checked as [`read_points`] and
/// [`check_points`] check them (before any work starts), to be read again
/// with [`CheckedPoints::stream`].
pub fn check_earlier(dir: &Path, m: &Manifest) -> Result<CheckedPoints, StudyError> {
    let mut s = scan(dir, m)?;
    if let Some(e) = s.wrong.take() {
        return Err(e);
    }
    Ok(CheckedPoints::of_scan(dir, m, s))
}

enum Current {
    /// Its points are `indices[start..end]`.
    Files {
        dir: PathBuf,
        // Boxed: a reader holds two CSV readers' state.
        reader: Box<PointReader>,
        check: PointCheck,
        start: usize,
        end: usize,
    },
    Memory(std::vec::IntoIter<SweepPoint>),
}

/// The points of [`CheckedPoints`] read again in index order; a file
/// changed since the first pass (another index, a point that no longer
/// passes the check) is an error naming it.
pub struct PointStream {
    indices: Vec<usize>,
    at: usize,
    parts: std::vec::IntoIter<Part>,
    current: Option<Current>,
    ahead: Option<SweepPoint>,
}

impl PointStream {
    fn pull(&mut self) -> Result<Option<SweepPoint>, StudyError> {
        loop {
            let Some(current) = &mut self.current else {
                self.current = match self.parts.next() {
                    None => return Ok(None),
                    Some(Part::Memory(p)) => Some(Current::Memory(p.into_iter())),
                    Some(Part::Files { dir, manifest, n }) => Some(Current::Files {
                        reader: Box::new(PointReader::open(&dir)?),
                        check: PointCheck::new(&dir, &manifest),
                        dir,
                        start: self.at,
                        end: self.at + n,
                    }),
                };
                continue;
            };
            let p = match current {
                Current::Memory(it) => it.next(),
                Current::Files { dir, reader, check, start, end } => {
                    let p = reader.next().transpose()?;
                    let want = self.indices[..*end].get(self.at).copied();
                    let got = p.as_ref().map(|p| p.index);
                    if got != want {
                        let show = |i: Option<usize>| i.map_or("none".into(), |i| i.to_string());
                        return Err(StudyError::Input(format!(
                            "{}: sweep.csv changed after it was checked (its point {}: index {} where it was {}); run again",
                            dir.display(),
                            self.at - *start + 1,
                            show(got),
                            show(want)
                        )));
                    }
                    if let Some(p) = &p {
                        check.point(p)?;
                    }
                    p
                }
            };
            match p {
                Some(p) => {
                    self.at += 1;
                    return Ok(Some(p));
                }
                None => self.current = None,
            }
        }
    }

    /// The next point if its index is below `limit` (any, without one).
    pub fn next_before(&mut self, limit: Option<usize>) -> Result<Option<SweepPoint>, StudyError> {
        if self.ahead.is_none() {
            self.ahead = self.pull()?;
        }
        match &self.ahead {
            Some(p) if limit.is_none_or(|l| p.index < l) => Ok(self.ahead.take()),
            _ => Ok(None),
        }
    }
}
