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

/// One row of trace.csv (each f64 in its shortest round-trip form, as
/// `zmij` writes it: about ten times faster than `Display` and twice as fast
/// as `ryu`, and it parses back to the same bits), the mode as `slip+`,
/// `slip-` or `stick`, appended to `row` with its newline.
pub fn sample_row(s: &Sample, row: &mut String) {
    // The numeric columns in order; `mode` goes after the seventh (X).
    let all = crate::export::numeric_row(s);
    let (nums, rest) = all.split_at(7);
    let mut buf = zmij::Buffer::new();
    let mut num = |row: &mut String, v: f64| push_f64(row, &mut buf, v);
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

/// `v` as trace.csv writes it: whole numbers without `.0` (`1`, not `1.0`),
/// positive exponents without `+` (`1e22`): the text the files have always
/// had, so old files compare byte for byte.
fn push_f64(row: &mut String, buf: &mut zmij::Buffer, v: f64) {
    if !v.is_finite() {
        row.push_str(&v.to_string());
        return;
    }
    let t = buf.format_finite(v);
    let t = t.strip_suffix(".0").unwrap_or(t);
    // `+` appears only in `e+NN`, which zmij writes from 1e16 on: most
    // numbers skip the search (this runs for every number of the trace).
    let plus = if v.abs() >= 1e15 { t.find('+') } else { None };
    match plus {
        Some(plus) => {
            row.push_str(&t[..plus]);
            row.push_str(&t[plus + 1..]);
        }
        None => row.push_str(t),
    }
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

/// Samples per batch handed to the writer thread (about 40 kB).
const BATCH: usize = 256;
/// Batches in flight at most: memory stays flat however long the run.
const IN_FLIGHT: usize = 8;

/// Streams samples to a trace.csv as an engine produces them (memory flat in
/// the run's length). Formatting the numbers costs more than the ODE solve
/// that makes them, so batches of samples go to a thread that formats and
/// writes while the engine goes on. The first I/O error is kept and returned
/// by [`TraceWriter::finish`]; later samples are dropped.
pub struct TraceWriter {
    path: PathBuf,
    batch: Vec<Sample>,
    to_writer: Option<std::sync::mpsc::SyncSender<Vec<Sample>>>,
    /// Batches the writer is done with, filled again: the engine's thread
    /// does not allocate one per batch for the writer's thread to free.
    recycled: std::sync::mpsc::Receiver<Vec<Sample>>,
    writer: Option<std::thread::JoinHandle<std::io::Result<Option<f64>>>>,
}

impl TraceWriter {
    /// Create `path`, write the header and start the writer thread.
    pub fn create(path: &Path) -> Result<TraceWriter, OutputError> {
        let f = fs::File::create(path).map_err(io(path))?;
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<Sample>>(IN_FLIGHT);
        let (back, recycled) = std::sync::mpsc::channel::<Vec<Sample>>();
        let writer = std::thread::Builder::new()
            .name("trace.csv".into())
            .spawn(move || write_batches(f, rx, back))
            .map_err(io(path))?;
        Ok(TraceWriter {
            path: path.to_path_buf(),
            batch: Vec::with_capacity(BATCH),
            to_writer: Some(tx),
            recycled,
            writer: Some(writer),
        })
    }

    /// Append one sample.
    pub fn sample(&mut self, s: &Sample) {
        self.batch.push(*s);
        if self.batch.len() == BATCH {
            self.send();
        }
    }

    fn send(&mut self) {
        let empty = self.recycled.try_recv().unwrap_or_else(|_| Vec::with_capacity(BATCH));
        let batch = std::mem::replace(&mut self.batch, empty);
        // A writer that stopped on an error has hung up: its error is what
        // `finish` reports, so the batch is dropped here.
        if let Some(tx) = &self.to_writer {
            let _ = tx.send(batch);
        }
    }

    /// Flush and sync; the first error of the run, if any, or the CPU time
    /// the writer thread took (s; `None` where the system does not say).
    pub fn finish(mut self) -> Result<Option<f64>, OutputError> {
        if !self.batch.is_empty() {
            self.send();
        }
        self.to_writer = None;
        let done = self.writer.take().map(|w| w.join());
        match done {
            Some(Ok(Ok(cpu))) => Ok(cpu),
            None => Ok(None),
            Some(Ok(Err(source))) => Err(OutputError::Io { path: self.path.clone(), source }),
            Some(Err(_)) => Err(OutputError::Io {
                path: self.path.clone(),
                source: std::io::Error::other("the trace writer thread stopped"),
            }),
        }
    }
}

impl super::TraceObserver for TraceWriter {
    fn sample(&mut self, s: &Sample) {
        TraceWriter::sample(self, s);
    }
    /// trace.csv has no switch rows (the mode column shows them).
    fn switch(&mut self, _: &super::ModeSwitch) {}
}

impl Drop for TraceWriter {
    /// A run that failed still waits for its writer, so that nothing writes
    /// into the run's private directory once the caller removes it.
    fn drop(&mut self) {
        self.to_writer = None;
        if let Some(w) = self.writer.take() {
            let _ = w.join();
        }
    }
}

/// Bytes between two starts of write-back (see [`start_writeback`]).
const WRITEBACK_EVERY: u64 = 1 << 18;

/// The writer thread: the header, then each batch formatted and written in
/// order (a batch is one `write`, so no second buffer); synced when the
/// sender hangs up. Stops at the first error; else its CPU time (s).
fn write_batches(
    mut f: fs::File,
    rx: std::sync::mpsc::Receiver<Vec<Sample>>,
    back: std::sync::mpsc::Sender<Vec<Sample>>,
) -> std::io::Result<Option<f64>> {
    let header = header_row();
    f.write_all(header.as_bytes())?;
    let (mut written, mut synced) = (header.len() as u64, 0);
    let mut text = String::with_capacity(BATCH * 400);
    for mut batch in rx {
        text.clear();
        for s in &batch {
            sample_row(s, &mut text);
        }
        batch.clear();
        // The engine may be done already: then the batch is freed here.
        let _ = back.send(batch);
        f.write_all(text.as_bytes())?;
        written += text.len() as u64;
        if written - synced >= WRITEBACK_EVERY {
            start_writeback(&f, synced, written);
            synced = written;
        }
    }
    f.sync_data()?;
    Ok(crate::bench::thread_cpu_s())
}

/// Ask the kernel to start writing bytes `from..to` of `f` to disk without
/// waiting (Linux's `sync_file_range`): the final `sync_data` then waits for
/// the tail only (on a 2.2 MB trace, ~1 ms less of the run's end). Advice:
/// an error here changes nothing, `sync_data` reports what matters.
#[cfg(target_os = "linux")]
fn start_writeback(f: &fs::File, from: u64, to: u64) {
    use std::os::fd::AsRawFd;
    let (Ok(from), Ok(len)) = (i64::try_from(from), i64::try_from(to - from)) else {
        return;
    };
    // SAFETY: a system call on a descriptor that `f` keeps open for the call;
    // it reads and writes no memory of this process.
    unsafe {
        libc::sync_file_range(f.as_raw_fd(), from, len, libc::SYNC_FILE_RANGE_WRITE);
    }
}

#[cfg(not(target_os = "linux"))]
fn start_writeback(_: &fs::File, _: u64, _: u64) {}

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

#[cfg(test)]
mod tests {
    use super::push_f64;

    fn text(v: f64) -> String {
        let mut row = String::new();
        push_f64(&mut row, &mut zmij::Buffer::new(), v);
        row
    }

    #[test]
    fn numbers_keep_the_text_trace_csv_always_had() {
        // What ryu and `Display` wrote before zmij: whole numbers without
        // `.0`, exponents without `+`.
        let cases = [
            (1.0, "1"),
            (-0.0, "-0"),
            (0.0, "0"),
            (100.0, "100"),
            (0.1, "0.1"),
            (1e-5, "0.00001"),
            (1e-7, "1e-7"),
            (-2.5e-12, "-2.5e-12"),
            (1e15, "1000000000000000"),
            (1e16, "1e16"),
            (-1.2345678901234568e17, "-1.2345678901234568e17"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (v, want) in cases {
            assert_eq!(text(v), want, "{v:e}");
        }
    }

    /// A full disk (Linux's /dev/full fails every write with ENOSPC): the
    /// writer thread stops at its first error, later samples are dropped
    /// without blocking the engine, and `finish` names the file.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_write_error_on_the_writer_thread_is_returned_by_finish() {
        let model = crate::scene::load("paper-fig6-rho0.9", &[]).unwrap();
        let trace = crate::ode::run(&model).unwrap();
        let path = std::path::Path::new("/dev/full");
        let mut w = super::TraceWriter::create(path).unwrap();
        for s in &trace.samples {
            w.sample(s);
        }
        match w.finish() {
            Err(crate::error::OutputError::Io { path: p, source }) => {
                assert_eq!(p, path);
                assert_eq!(source.raw_os_error(), Some(28), "{source}"); // ENOSPC
            }
            other => panic!("expected the write error, got {other:?}"),
        }
    }

    proptest::proptest! {
        #[test]
        fn every_finite_f64_parses_back_to_its_bits(bits in proptest::num::u64::ANY) {
            let v = f64::from_bits(bits);
            proptest::prop_assume!(v.is_finite());
            let t = text(v);
            proptest::prop_assert!(!t.contains('+'), "{}", t);
            proptest::prop_assert_eq!(t.parse::<f64>().unwrap().to_bits(), bits);
        }
    }
}
