//! `trace.csv` and `summary.json`, written atomically (temp file + rename) so
//! that a failed run leaves nothing half-written.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::{Sample, Summary, Trace};
use crate::error::OutputError;

/// The contract columns first (issue #2), then the energy columns.
pub const COLUMNS: [&str; 19] = [
    "t_s",
    "tau",
    "theta_rad",
    "theta_dot_rad_s",
    "x_m",
    "x_dot_m_s",
    "X",
    "mode",
    "normal_force_n",
    "friction_force_n",
    "torque_nm",
    "power_w",
    "kinetic_energy_j",
    "potential_energy_j",
    "spring_energy_j",
    "motor_work_j",
    "damper_loss_j",
    "friction_loss_j",
    "abs_motor_work_j",
];

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.to_path_buf(), source }
}

/// A temporary sibling of `path` that no other writer uses (process id and
/// a per-process counter in the name).
pub fn private_sibling(path: &Path, tag: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path.file_name().map_or("out".into(), |f| f.to_string_lossy().to_string());
    path.with_file_name(format!(".{name}.{}.{n}.{tag}", std::process::id()))
}

/// Write `bytes` to `path` through a private temporary sibling and a rename
/// (making the parent directories first).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
    {
        fs::create_dir_all(dir).map_err(io(dir))?;
    }
    write_atomic_in(path, bytes)
}

/// [`write_atomic`] into a directory that must exist already (a run's
/// private directory: if an interrupt removed it, this fails rather than
/// making it again).
pub fn write_atomic_in(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp: PathBuf = private_sibling(path, "partial");
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io(path))
}

/// Rows of strings as CSV bytes (the first row is the header).
pub fn csv_bytes<R: AsRef<[String]>>(rows: &[R]) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    for r in rows {
        w.write_record(r.as_ref())?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// One row of trace.csv (each f64 in its shortest round-trip form, as the
/// `ryu` crate writes it: about ten times faster than `Display`, and it
/// parses back to the same bits), the mode as `slip+`, `slip-` or `stick`,
/// appended to `row` with its newline.
pub fn sample_row(s: &Sample, row: &mut String) {
    // The numeric columns in order; `mode` goes after the seventh (X).
    let all = crate::export::numeric_row(s);
    let (nums, rest) = all.split_at(7);
    let mut buf = ryu::Buffer::new();
    let mut num = |row: &mut String, v: f64| {
        if v.is_finite() {
            let t = buf.format_finite(v);
            // ryu writes whole numbers as `1.0`; keep them short like `1`.
            row.push_str(t.strip_suffix(".0").unwrap_or(t));
        } else {
            row.push_str(&v.to_string());
        }
    };
    for &v in nums {
        num(row, v);
        row.push(',');
    }
    row.push_str(s.mode.as_str());
    for &v in rest {
        row.push(',');
        num(row, v);
    }
    row.push('\n');
}

/// The header line of trace.csv.
pub fn header_row() -> String {
    let mut h = COLUMNS.join(",");
    h.push('\n');
    h
}

/// trace.csv of an in-memory trace (cannot fail: the `Result` keeps the
/// signature of a writer).
pub fn trace_csv(trace: &Trace) -> Result<Vec<u8>, OutputError> {
    let mut out = header_row();
    for s in &trace.samples {
        sample_row(s, &mut out);
    }
    Ok(out.into_bytes())
}

/// Streams samples to a trace.csv as an engine produces them (memory flat in
/// the run's length). The first I/O error is kept and returned by
/// [`TraceWriter::finish`]; later samples are dropped.
pub struct TraceWriter {
    path: PathBuf,
    out: std::io::BufWriter<fs::File>,
    row: String,
    error: Option<std::io::Error>,
}

impl TraceWriter {
    /// Create `path` and write the header.
    pub fn create(path: &Path) -> Result<TraceWriter, OutputError> {
        let f = fs::File::create(path).map_err(io(path))?;
        let mut w = TraceWriter {
            path: path.to_path_buf(),
            out: std::io::BufWriter::with_capacity(1 << 16, f),
            row: String::with_capacity(512),
            error: None,
        };
        w.write_str(&header_row());
        Ok(w)
    }

    fn write_str(&mut self, s: &str) {
        if self.error.is_none()
            && let Err(e) = self.out.write_all(s.as_bytes())
        {
            self.error = Some(e);
        }
    }

    /// Append one sample.
    pub fn sample(&mut self, s: &Sample) {
        let mut row = std::mem::take(&mut self.row);
        row.clear();
        sample_row(s, &mut row);
        self.write_str(&row);
        self.row = row;
    }

    /// Flush and sync; the first error of the run, if any.
    pub fn finish(mut self) -> Result<(), OutputError> {
        if let Some(e) = self.error.take() {
            return Err(OutputError::Io { path: self.path, source: e });
        }
        let r = self.out.flush().and_then(|_| self.out.get_ref().sync_data());
        r.map_err(|source| OutputError::Io { path: self.path.clone(), source })
    }
}

/// Write `DIR/trace.csv` and `DIR/summary.json`.
pub fn write_run(dir: &Path, trace: &Trace, summary: &Summary) -> Result<(), OutputError> {
    let csv_path = dir.join("trace.csv");
    let bytes = trace_csv(trace)?;
    let json_path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary)
        .map_err(|source| OutputError::Json { path: json_path.clone(), source })?;
    write_atomic(&csv_path, &bytes)?;
    write_atomic(&json_path, &json)
}
