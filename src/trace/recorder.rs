//! A run streamed to disk: trace.csv written as the engine produces samples,
//! the summary accumulated on the way (memory flat in the run's length).

use std::path::Path;

use super::csv::TraceWriter;
use super::{ModeSwitch, RunMeta, Sample, Summary, SummaryBuilder, TraceObserver};
use crate::error::OutputError;
use crate::model::{Mode, Model};

/// Writes `DIR/trace.csv` and accumulates the summary of one engine's run.
pub struct Recorder<'a> {
    writer: TraceWriter,
    builder: SummaryBuilder,
    progress: &'a dyn Fn(f64),
}

impl<'a> Recorder<'a> {
    /// Start recording a run of `model` into `dir`; `progress` is told the
    /// simulated time of every sample (s).
    pub fn create(
        model: &Model,
        dir: &Path,
        progress: &'a dyn Fn(f64),
    ) -> Result<Self, OutputError> {
        Ok(Recorder {
            writer: TraceWriter::create(&dir.join("trace.csv"))?,
            builder: SummaryBuilder::new(Mode::Stick, 0.0, model.duration_s()),
            progress,
        })
    }

    /// Close trace.csv and give the summary of the run.
    pub fn finish(mut self, scene: &str, meta: &RunMeta) -> Result<Summary, OutputError> {
        self.writer.finish()?;
        self.builder.settle(meta);
        Ok(self.builder.finish(
            scene,
            &meta.engine,
            meta.status,
            meta.liftoff_t_s,
            meta.engine_stats.clone(),
        ))
    }
}

impl TraceObserver for Recorder<'_> {
    fn sample(&mut self, s: &Sample) {
        self.writer.sample(s);
        self.builder.observe(s.t_s, s.x_m, s.normal_force_n);
        self.builder.sample(s);
        (self.progress)(s.t_s);
    }
    fn switch(&mut self, s: &ModeSwitch) {
        self.builder.switch(s);
    }
}
