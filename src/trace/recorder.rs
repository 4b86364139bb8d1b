//! A run observed once: each sample goes to its destination (trace.csv for
//! the CLI, memory for Python and the studies) and into the summary on the
//! way, while it is fresh (memory flat in the run's length when streamed).

use std::path::Path;

use super::stream::TraceWriter;
use super::{ModeSwitch, RunMeta, Sample, Summary, SummaryBuilder, TraceObserver};
use crate::error::OutputError;
use crate::model::{Mode, Model};

/// Any observer `O`, plus the summary of the run accumulated as the samples
/// pass (the same numbers as [`Summary::of`] on the whole trace, without a
/// second pass over it).
pub struct Summarizing<'a, O> {
    inner: O,
    builder: SummaryBuilder,
    progress: &'a dyn Fn(f64),
}

impl<'a, O: TraceObserver> Summarizing<'a, O> {
    /// Observe a run of `model` into `inner`; `progress` is told the
    /// simulated time of every sample (s).
    pub fn new(model: &Model, inner: O, progress: &'a dyn Fn(f64)) -> Self {
        Summarizing {
            inner,
            builder: SummaryBuilder::new(Mode::Stick, 0.0, model.duration_s()),
            progress,
        }
    }

    /// The observer back, and the summary of the run.
    pub fn finish(mut self, scene: &str, meta: &RunMeta) -> (O, Summary) {
        self.builder.settle(meta);
        let summary = self.builder.finish(
            scene,
            &meta.engine,
            meta.status,
            meta.liftoff_t_s,
            meta.engine_stats.clone(),
        );
        (self.inner, summary)
    }
}

impl<O: TraceObserver> TraceObserver for Summarizing<'_, O> {
    fn sample(&mut self, s: &Sample) {
        self.inner.sample(s);
        self.builder.observe(s.t_s, s.x_m, s.normal_force_n);
        self.builder.sample(s);
        (self.progress)(s.t_s);
    }
    fn switch(&mut self, s: &ModeSwitch) {
        self.inner.switch(s);
        self.builder.switch(s);
    }
    fn stop(&self) -> bool {
        self.inner.stop()
    }
}

/// Writes `DIR/trace.csv` and accumulates the summary of one engine's run.
pub struct Recorder<'a>(Summarizing<'a, TraceWriter>);

impl<'a> Recorder<'a> {
    /// Start recording a run of `model` into `dir`; `progress` is told the
    /// simulated time of every sample (s).
    pub fn create(
        model: &Model,
        dir: &Path,
        progress: &'a dyn Fn(f64),
    ) -> Result<Self, OutputError> {
        let writer = TraceWriter::create(&dir.join("trace.csv"))?;
        Ok(Recorder(Summarizing::new(model, writer, progress)))
    }

    /// The summary of the run, with trace.csv's last rows handed over: its
    /// writer thread formats, writes and syncs them while the caller writes
    /// the summary; [`Closing::wait`] then waits for trace.csv.
    pub fn finish(self, scene: &str, meta: &RunMeta) -> (Summary, Closing) {
        let (mut writer, summary) = self.0.finish(scene, meta);
        writer.hang_up();
        (summary, Closing(writer))
    }
}

/// A trace.csv whose last rows are being written (see [`Recorder::finish`]).
/// Dropped without [`Closing::wait`] (the caller failed), it still waits
/// for the writer thread, so nothing writes into a directory being removed.
#[must_use = "`wait` says whether trace.csv was written"]
pub struct Closing(TraceWriter);

impl Closing {
    /// How trace.csv's rows were shared between the two threads.
    pub fn split(&self) -> super::stream::BatchSplit {
        self.0.split()
    }

    /// trace.csv synced and closed: the first error of the run, if any, or
    /// what its writer thread says of its work.
    pub fn wait(self) -> Result<super::stream::WriterEnd, OutputError> {
        self.0.finish()
    }
}

impl TraceObserver for Recorder<'_> {
    fn sample(&mut self, s: &Sample) {
        self.0.sample(s);
    }
    fn switch(&mut self, s: &ModeSwitch) {
        self.0.switch(s);
    }
}

/// Run `model` on `engine` into `inner`, summarised on the way: the observer
/// back, what the engine said, and the summary `capsim run` writes.
pub fn run_observed<O: TraceObserver>(
    model: &Model,
    engine: crate::engine::Engine,
    inner: O,
) -> Result<(O, RunMeta, Summary), crate::error::SimError> {
    let mut obs = Summarizing::new(model, inner, &|_| {});
    let meta = engine.run_streaming(model, &mut obs)?;
    let (inner, summary) = obs.finish(model.name(), &meta);
    Ok((inner, meta, summary))
}
