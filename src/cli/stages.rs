//! `capsim run --timings`: where a run's wall time goes, stage by stage,
//! counted from the start of `main`. What comes before `main` (starting the
//! process, loading and relocating the binary) is what `capsim --version`
//! takes as a whole process. After the table, the CPU time of each thread:
//! the writer's runs beside the solve, so the wall total does not show it.

use std::sync::OnceLock;
use std::time::Instant;

static START: OnceLock<Instant> = OnceLock::new();

/// Mark the start of `main` (the origin of every stage time).
pub fn start() {
    START.get_or_init(Instant::now);
}

/// The stages of one run and the wall time each took, ms; empty when off.
pub struct Stages {
    on: bool,
    last_s: f64,
    rows: Vec<(String, f64)>,
    /// CPU times (ms) shown after the table, not part of the wall total.
    cpu: Vec<(String, f64)>,
    /// Counts shown last (how the work was shared).
    notes: Vec<String>,
}

impl Stages {
    /// Stages timed from here on if `on` (the first is argument parsing).
    pub fn new(on: bool) -> Stages {
        let mut s = Stages { on, last_s: 0.0, rows: vec![], cpu: vec![], notes: vec![] };
        s.mark("arguments parsed (from the start of main)");
        s
    }

    /// The stage `what` ended now.
    pub fn mark(&mut self, what: &str) {
        if !self.on {
            return;
        }
        let t = START.get().map_or(0.0, |s| s.elapsed().as_secs_f64());
        self.rows.push((what.to_string(), (t - self.last_s) * 1e3));
        self.last_s = t;
    }

    /// A thread took `cpu_s` of CPU time doing `what` (shown if known).
    pub fn cpu(&mut self, what: &str, cpu_s: Option<f64>) {
        if let (true, Some(c)) = (self.on, cpu_s) {
            self.cpu.push((what.to_string(), c * 1e3));
        }
    }

    /// A line after the CPU times (built only when on).
    pub fn note(&mut self, line: impl FnOnce() -> String) {
        if self.on {
            self.notes.push(line());
        }
    }

    /// The table on stderr (nothing when off).
    pub fn print(&self) {
        if !self.on {
            return;
        }
        for (what, ms) in &self.rows {
            errln!("{ms:9.3} ms  {what}");
        }
        errln!("{:9.3} ms  total from the start of main", self.last_s * 1e3);
        for (what, ms) in &self.cpu {
            errln!("{ms:9.3} ms  CPU time of {what}");
        }
        for line in &self.notes {
            errln!("{line}");
        }
    }
}
