//! trace.csv streamed as an engine makes its samples: memory flat in the
//! run's length, the formatting shared between the engine's thread and a
//! writer thread.
//!
//! Formatting 19 numbers a row costs about as much as the ODE solve that
//! makes them, so the rows are formatted on a second thread while the
//! engine goes on. When that thread falls behind (`BEHIND` batches waiting
//! for it), the engine's thread formats the next batch itself and hands over
//! text: neither thread waits for the other, and the run's end waits for a
//! few batches at most. Either thread writes the same bytes, in order.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, SyncSender};

use super::Sample;
use super::apart::{Apart, EngineCpu};
use super::csv::{header_row, io, sample_row};
use crate::error::OutputError;

/// Samples per batch (about 10 kB of samples, 22 kB of text): small, so
/// that the run's end waits for little; the writer thread takes them
/// without being woken (see [`next_batch`]).
const BATCH: usize = 64;
/// Bytes of text a batch takes, with room to spare.
const BATCH_TEXT: usize = BATCH * 400;
/// Batches in flight at most: memory stays flat however long the run.
const IN_FLIGHT: usize = 8;
/// Batches waiting for the writer thread at which the engine's thread
/// formats the next one itself. Not at the first: the queue then absorbs
/// the writer's hiccups (a slow `write`) instead of the engine taking a
/// batch the writer was about to take, and a trace the writer cannot keep
/// up with (ten times denser) is written 10 % sooner (`python3
/// scripts/compare-run.py OLD NEW --set run.output_interval_s=0.001`); the
/// run's end waits for at most four batches (~0.2 ms).
const BEHIND: usize = 4;

/// What the engine's thread hands the writer thread, in row order.
enum Batch {
    /// Samples for the writer to format.
    Samples(Vec<Sample>),
    /// Rows the engine's thread formatted because the writer was behind.
    Rows(Vec<u8>),
}

/// How the rows of a trace.csv were shared: batches in all and those the
/// engine's thread formatted itself (the writer thread behind, or the last
/// one). `capsim run --timings` prints it: at the default density a few in
/// a hundred, which is what the solve stage loses to the writer.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BatchSplit {
    /// Batches of rows handed to the writer thread.
    pub batches: usize,
    /// Of those, the ones the engine's thread formatted.
    pub by_engine: usize,
}

/// What the writer thread says at its end (for `capsim run --timings`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WriterEnd {
    /// Its CPU time (s; `None` where the system does not say).
    pub cpu_s: Option<f64>,
    /// How many times it stepped off the engine's processor
    /// ([`super::apart`]).
    pub moves: u32,
}

/// Buffers the writer thread is done with, for the engine's thread to fill
/// again: neither thread allocates one per batch for the other to free.
struct Spares {
    samples: Receiver<Vec<Sample>>,
    rows: Receiver<Vec<u8>>,
}

/// Streams samples to a trace.csv. The first I/O error is kept and returned
/// by [`TraceWriter::finish`]; later samples are dropped.
pub struct TraceWriter {
    path: PathBuf,
    batch: Vec<Sample>,
    /// `None` once the writer thread has stopped (on an error) or at the end.
    to_writer: Option<SyncSender<Batch>>,
    spares: Spares,
    /// Batches sent that the writer thread has not yet taken: `BEHIND` of
    /// them means it is behind.
    waiting: Arc<AtomicUsize>,
    /// Where this thread runs, for the writer thread to keep off.
    engine_cpu: EngineCpu,
    writer: Option<std::thread::JoinHandle<()>>,
    /// Batches handed over, and how many of them this thread formatted.
    split: BatchSplit,
    /// What the writer thread ended with, sent once trace.csv is synced and
    /// closed (before the thread itself ends).
    done: Receiver<std::io::Result<WriterEnd>>,
}

impl TraceWriter {
    /// Create `path` and start the writer thread (the header goes out with
    /// the first chunk of rows, or at the end).
    pub fn create(path: &Path) -> Result<TraceWriter, OutputError> {
        let f = fs::File::create(path).map_err(io(path))?;
        let (tx, rx) = std::sync::mpsc::sync_channel::<Batch>(IN_FLIGHT);
        let (samples_back, samples) = std::sync::mpsc::channel();
        let (rows_back, rows) = std::sync::mpsc::channel();
        let waiting = Arc::new(AtomicUsize::new(0));
        let writer_waiting = Arc::clone(&waiting);
        let engine_cpu = EngineCpu::default();
        engine_cpu.publish();
        let apart = engine_cpu.clone();
        let (done_tx, done) = std::sync::mpsc::channel();
        let writer = std::thread::Builder::new()
            .name("trace.csv".into())
            .spawn(move || {
                let apart = Apart::new(apart);
                let _ = done_tx.send(write_batches(
                    f,
                    rx,
                    writer_waiting,
                    apart,
                    samples_back,
                    rows_back,
                ));
            })
            .map_err(io(path))?;
        Ok(TraceWriter {
            path: path.to_path_buf(),
            batch: Vec::with_capacity(BATCH),
            to_writer: Some(tx),
            spares: Spares { samples, rows },
            waiting,
            engine_cpu,
            writer: Some(writer),
            split: BatchSplit::default(),
            done,
        })
    }

    /// Append one sample.
    pub fn sample(&mut self, s: &Sample) {
        self.batch.push(*s);
        if self.batch.len() == BATCH {
            self.send(false);
        }
    }

    /// Hand the current batch over: as samples while the writer keeps up, as
    /// formatted rows when it is behind or when this is the run's `last`,
    /// partial batch (this thread has nothing else to do then; a last batch
    /// that fills up goes from `sample` like the others).
    fn send(&mut self, last: bool) {
        let Some(tx) = &self.to_writer else {
            // The writer stopped on an error, which `finish` reports.
            self.batch.clear();
            return;
        };
        self.engine_cpu.publish();
        let behind = self.waiting.load(Ordering::Acquire) >= BEHIND;
        self.split.batches += 1;
        self.split.by_engine += usize::from(behind || last);
        let batch = if behind || last {
            let mut rows =
                self.spares.rows.try_recv().unwrap_or_else(|_| Vec::with_capacity(BATCH_TEXT));
            rows.clear();
            for s in &self.batch {
                sample_row(s, &mut rows);
            }
            self.batch.clear();
            Batch::Rows(rows)
        } else {
            let empty =
                self.spares.samples.try_recv().unwrap_or_else(|_| Vec::with_capacity(BATCH));
            Batch::Samples(std::mem::replace(&mut self.batch, empty))
        };
        self.waiting.fetch_add(1, Ordering::AcqRel);
        if tx.send(batch).is_err() {
            self.to_writer = None;
        }
    }

    /// Hand over the last rows and hang up: the writer thread formats,
    /// writes and syncs what it still has while the caller goes on (with
    /// summary.json); [`TraceWriter::finish`] then waits for it.
    pub fn hang_up(&mut self) {
        if !self.batch.is_empty() {
            self.send(true);
        }
        self.to_writer = None;
    }

    /// How the batches handed over so far were shared.
    pub fn split(&self) -> BatchSplit {
        self.split
    }

    /// Flush and sync; the first error of the run, if any, or what the
    /// writer thread says of its work.
    pub fn finish(mut self) -> Result<WriterEnd, OutputError> {
        self.hang_up();
        match self.done.recv() {
            Ok(result) => {
                // The file is synced and closed: the thread's own end (its
                // stacks unmapped) need not hold up the run's (~30 µs).
                drop(self.writer.take());
                result.map_err(|source| OutputError::Io { path: self.path.clone(), source })
            }
            // It panicked before it could say (Drop joins it).
            Err(_) => Err(OutputError::Io {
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

/// Bytes between two starts of write-back ([`super::sync::start_writeback`]):
/// the final `sync_data` then waits for the tail only (on a 2.2 MB trace,
/// ~1 ms less of the run's end).
const WRITEBACK_EVERY: u64 = 1 << 18;

/// Bytes of one `write` of trace.csv: the text goes out in whole chunks of
/// this size at offsets that are multiples of it, the rest kept for the
/// next batch (likely why: the file system can cache whole aligned chunks
/// in large pages). 2.2 MB written to this machine's ext4 disk in 64 kB
/// chunks took 0.46 ms, in the batches' own ~22 kB 1.2 ms (a throwaway C
/// program, each size in turn), and the writer thread, no longer behind,
/// leaves the engine's thread a quarter of the batches it formatted (a
/// median 5 of 102 against 21): a whole run per-pair 0.934 over 150 pairs
/// (`python3 scripts/compare-run.py OLD NEW --pairs 150 --timings --dir
/// /tmp/cmp`). 128 kB chunks were level with 64 kB; no gain on tmpfs.
const CHUNK: usize = 1 << 16;

/// The writer thread: the header, then each batch (formatted here if it
/// came as samples) in order, written in [`CHUNK`]s; the rest and the sync
/// when the sender hangs up. Stops at the first error; else its CPU time
/// and moves.
fn write_batches(
    mut f: fs::File,
    rx: Receiver<Batch>,
    waiting: Arc<AtomicUsize>,
    mut apart: Apart,
    samples_back: Sender<Vec<Sample>>,
    rows_back: Sender<Vec<u8>>,
) -> std::io::Result<WriterEnd> {
    // Room for a chunk's rest and one batch.
    let mut text = Vec::with_capacity(CHUNK + BATCH_TEXT);
    text.extend_from_slice(header_row().as_bytes());
    let (mut written, mut synced) = (0u64, 0u64);
    let mut quick = true;
    while let Some(batch) = next_batch(&rx, &mut quick) {
        waiting.fetch_sub(1, Ordering::AcqRel);
        apart.check();
        // The engine may be done already: then a spare is freed here.
        match batch {
            Batch::Samples(mut samples) => {
                for s in &samples {
                    sample_row(s, &mut text);
                }
                samples.clear();
                let _ = samples_back.send(samples);
            }
            Batch::Rows(rows) => {
                text.extend_from_slice(&rows);
                let _ = rows_back.send(rows);
            }
        }
        let whole = text.len() / CHUNK * CHUNK;
        if whole > 0 {
            f.write_all(&text[..whole])?;
            text.drain(..whole);
            written += whole as u64;
            if written - synced >= WRITEBACK_EVERY && super::sync::on() {
                super::sync::start_writeback(&f, synced, written - synced);
                synced = written;
            }
        }
    }
    f.write_all(&text)?;
    super::sync::data(&f)?;
    Ok(WriterEnd { cpu_s: crate::cpu_time::thread_cpu_s(), moves: apart.moves })
}

/// How long the writer thread stays awake for the next batch before it
/// sleeps until one is sent.
const AWAKE: std::time::Duration = std::time::Duration::from_micros(500);

/// The next batch, or `None` once the engine's thread has hung up.
///
/// While batches come `quick`ly (the last wait was shorter than [`AWAKE`])
/// this thread looks for the next one, yielding the processor in between,
/// rather than sleeping: the engine's thread then sends the many small
/// batches (64 samples, so that the run's end waits for little) without
/// waking anyone, a system call and an interrupt of the other processor
/// each (`scripts/compare-run.py OLD NEW --timings` shows the stages). An
/// engine slower than that (the
/// rigid-body one) finds it asleep after the first long wait, and pays one
/// wake-up per batch, which is then little next to the batch's own time.
fn next_batch(rx: &Receiver<Batch>, quick: &mut bool) -> Option<Batch> {
    use std::sync::mpsc::TryRecvError;
    let since = std::time::Instant::now();
    while *quick && since.elapsed() < AWAKE {
        match rx.try_recv() {
            Ok(b) => return Some(b),
            Err(TryRecvError::Disconnected) => return None,
            Err(TryRecvError::Empty) => std::thread::yield_now(),
        }
    }
    let batch = rx.recv().ok();
    *quick = since.elapsed() < AWAKE;
    batch
}

#[cfg(test)]
mod tests {
    use super::TraceWriter;

    /// The rows are the same bytes whichever thread formatted them: a
    /// streamed trace.csv equals the one made in memory at once.
    #[test]
    fn a_streamed_trace_equals_the_one_made_at_once() {
        let model = crate::scene::load("paper-fig6-rho0.9", &[]).unwrap();
        let trace = crate::ode::run(&model).unwrap();
        let dir = std::env::temp_dir().join(format!("capsim-stream-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trace.csv");
        let mut w = TraceWriter::create(&path).unwrap();
        for s in &trace.samples {
            w.sample(s);
        }
        w.finish().unwrap();
        let streamed = std::fs::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(trace.samples.len() > 8 * super::BATCH, "{} samples", trace.samples.len());
        assert!(streamed == super::super::csv::trace_csv(&trace).unwrap());
    }

    /// Traces shorter than a chunk, and the first one longer (header and
    /// rows), come out whole: the rest is written at the end.
    #[test]
    fn traces_of_less_than_a_chunk_and_just_over_one_are_written_whole() {
        let model = crate::scene::load("paper-fig6-rho0.9", &[]).unwrap();
        let full = crate::ode::run(&model).unwrap();
        let header = super::header_row().len();
        // The fewest rows whose text, with the header, passes one chunk.
        let mut len = header;
        let over = full.samples.iter().position(|s| {
            let mut row = vec![];
            super::sample_row(s, &mut row);
            len += row.len();
            len > super::CHUNK
        });
        let over = over.expect("the trace is longer than a chunk") + 1;
        let dir = std::env::temp_dir().join(format!("capsim-short-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for n in [0, 1, 3, 2 * super::BATCH + 1, over - 1, over] {
            let mut trace = full.clone();
            trace.samples.truncate(n);
            let path = dir.join(format!("trace-{n}.csv"));
            let mut w = TraceWriter::create(&path).unwrap();
            for s in &trace.samples {
                w.sample(s);
            }
            w.finish().unwrap();
            let written = std::fs::read(&path).unwrap();
            assert!(written == super::super::csv::trace_csv(&trace).unwrap(), "{n} rows");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// An engine slower than the writer thread's wait (batches further apart
    /// than `AWAKE`): the thread sleeps between them, is woken by each, and
    /// the file is the same.
    #[test]
    fn batches_far_apart_reach_a_sleeping_writer_in_order() {
        let model = crate::scene::load("paper-fig6-rho0.9", &[]).unwrap();
        let mut trace = crate::ode::run(&model).unwrap();
        trace.samples.truncate(4 * super::BATCH + 7);
        let dir = std::env::temp_dir().join(format!("capsim-slow-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trace.csv");
        let mut w = TraceWriter::create(&path).unwrap();
        for (i, s) in trace.samples.iter().enumerate() {
            if i % super::BATCH == 0 {
                std::thread::sleep(3 * super::AWAKE);
            }
            w.sample(s);
        }
        w.finish().unwrap();
        let written = std::fs::read(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(written == super::super::csv::trace_csv(&trace).unwrap());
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
        let mut w = TraceWriter::create(path).unwrap();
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
}
