//! What the sweep tests share: a sweep directory's files, the small sweep
//! most of them run, and a manifest for a hand-made directory.

use std::path::Path;
use std::process::Output;

use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::{Manifest, SweepSpec, linspace};
use capsim::engine::Engine;

/// The command succeeded (else its stderr).
pub fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `p` as a command-line argument.
pub fn s(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

/// Every file of a directory, by name.
pub fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (e.file_name().to_string_lossy().to_string(), std::fs::read(e.path()).unwrap())
        })
        .collect();
    v.sort();
    v
}

/// A small sweep: 12 points of paper-fig3.
pub const SMALL: [&str; 10] = [
    "sweep",
    "paper-fig3",
    "--range",
    "0.5:2.0",
    "--steps",
    "12",
    "--transient",
    "20",
    "--record",
    "5",
];

/// The manifest `capsim sweep` writes for `spec` (a fixed transient of 20
/// periods, one shard), `done` of its points finished.
pub fn manifest(spec: &SweepSpec, done: usize) -> Manifest {
    let second = spec.second.as_ref();
    Manifest {
        capsim_version: "test".into(),
        scene: "paper-fig3".into(),
        params_hash: "0".into(),
        param: spec.param.clone(),
        range: [spec.values[0], spec.values[spec.values.len() - 1]],
        steps: spec.values.len(),
        param2: second.map(|a| a.param.clone()),
        range2: second.map(|a| [a.values[0], a.values[a.values.len() - 1]]),
        steps2: second.map(|a| a.values.len()),
        engine: "ode".into(),
        transient: "20".into(),
        record: spec.settings.record_periods,
        period_tol: 1e-6,
        shard: [0, 1],
        points: [0, spec.len()],
        done,
        complete: done == spec.len(),
    }
}

/// A ρ sweep of `paper-fig3` on the ODE engine: `n` values from `a` to `b`,
/// `transient` and `record` periods a point.
pub fn fig3_rho(a: f64, b: f64, n: usize, transient: usize, record: usize) -> SweepSpec {
    let s = SectionSettings {
        transient_periods: transient,
        record_periods: record,
        ..Default::default()
    };
    SweepSpec::new("paper-fig3", &[], "params.rho", linspace(a, b, n), Engine::Ode, s).unwrap()
}
