//! The study behind `capsim claims` (validation/PAPER_CLAIMS.md): the sweeps
//! and runs that the paper's Section 3 claims are checked against, in both
//! normal-force variants.

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use super::StudyError;
use crate::analysis::locate::{Feature, Located, locate};
use crate::analysis::poincare::SectionSettings;
use crate::analysis::sweep::{SweepPoint, SweepSpec, linspace, run};
use crate::engine::Engine;
use crate::error::SceneError;
use crate::model::Model;
use crate::trace::Summary;

/// The runs of Figs. 6 and 7, in the order the claims use them.
pub const RUN_SCENES: [&str; 5] = [
    "paper-fig6-rho0.9",
    "paper-fig6-rho1.5",
    "paper-fig6-rho5.0",
    "paper-fig7-rho0.5",
    "paper-fig7-rho0.7",
];

/// Bisection tolerance of the located changes, in the parameter.
pub const LOCATE_TOL: f64 = 1e-4;

/// The inputs, loaded once: a sweep spec per (figure, variant) and the
/// models of the single runs per variant.
pub struct ClaimsInputs {
    /// Fig. 3 (h = 1.5), ρ ∈ [0, 5.1]: rigid, paper.
    pub fig3: [SweepSpec; 2],
    /// The same at h = 1.
    pub fig3_h1: [SweepSpec; 2],
    /// Fig. 8, v ∈ [0.01, 5.1].
    pub fig8: [SweepSpec; 2],
    /// Figs. 6–7: (scene, rigid model, paper model).
    pub runs: Vec<(String, Model, Model)>,
}

fn spec(
    scene: &str,
    sets: &[String],
    param: &str,
    a: f64,
    b: f64,
    n: usize,
) -> Result<SweepSpec, SceneError> {
    SweepSpec::new(scene, sets, param, linspace(a, b, n), Engine::Ode, SectionSettings::default())
}

impl ClaimsInputs {
    /// Load every scene the claims need (built-in scenes: errors here are bugs in them).
    pub fn load() -> Result<ClaimsInputs, SceneError> {
        let set = |nf: &str| vec![format!("model.normal_force={nf}")];
        let h1 = |nf: &str| vec![format!("model.normal_force={nf}"), "params.h=1.0".into()];
        let fig3 = [
            spec("paper-fig3", &set("rigid"), "params.rho", 0.0, 5.1, 511)?,
            spec("paper-fig3", &set("paper"), "params.rho", 0.0, 5.1, 511)?,
        ];
        let fig3_h1 = [
            spec("paper-fig3", &h1("rigid"), "params.rho", 0.0, 5.1, 511)?,
            spec("paper-fig3", &h1("paper"), "params.rho", 0.0, 5.1, 511)?,
        ];
        let fig8 = [
            spec("paper-fig8", &set("rigid"), "params.v", 0.01, 5.1, 510)?,
            spec("paper-fig8", &set("paper"), "params.v", 0.01, 5.1, 510)?,
        ];
        let mut runs = vec![];
        for sc in RUN_SCENES {
            let rigid = crate::scene::load(sc, &set("rigid"))?;
            let paper = crate::scene::load(sc, &set("paper"))?;
            runs.push((sc.to_string(), rigid, paper));
        }
        Ok(ClaimsInputs { fig3, fig3_h1, fig8, runs })
    }
}

/// One sweep with its located stick onsets and period changes.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimSweep {
    /// Every point of the sweep.
    pub points: Vec<SweepPoint>,
    /// Located changes (stick onset first, then period changes).
    pub located: Vec<Located>,
}

/// A single run in both variants.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimRun {
    /// Scene name.
    pub scene: String,
    /// `rigid` normal force.
    pub rigid: Summary,
    /// `paper` normal force.
    pub paper: Summary,
}

/// Everything the claims report shows; index 0 is `rigid`, 1 is `paper`.
#[derive(Debug, Clone, Serialize)]
pub struct ClaimsStudy {
    /// Fig. 3, h = 1.5.
    pub fig3: [ClaimSweep; 2],
    /// Fig. 3, h = 1.
    pub fig3_h1: [ClaimSweep; 2],
    /// Fig. 8.
    pub fig8: [ClaimSweep; 2],
    /// Figs. 6–7.
    pub runs: Vec<ClaimRun>,
    /// The Fig. 3 points (either variant) that are not period 1 after the
    /// default transient, run again with [`LONG_TRANSIENT`] periods.
    pub long_transient: Vec<Recheck>,
    /// The section settings of every sweep (before the re-check).
    pub section: SectionSettings,
    /// The periodic orbit continued through ρ ∈ [0.77, 0.80] (both
    /// variants): what happens at the paper's "bifurcation".
    pub continuation: crate::analysis::continuation::ClaimStudy,
}

/// The ρ range continued for the 0.7915 claim.
pub const CONTINUATION_RANGE: (f64, f64) = (0.77, 0.80);

/// Transient periods of the re-check of points that are not period 1.
pub const LONG_TRANSIENT: usize = 1000;

/// A point re-run with a long transient.
#[derive(Debug, Clone, Serialize)]
pub struct Recheck {
    /// Variant index (0 rigid, 1 paper).
    pub variant: usize,
    /// The parameter value.
    pub value: f64,
    /// Its period after the long transient.
    pub period: Option<usize>,
}

/// Re-run the points of `sw` that are not period 1 with a long transient.
fn recheck(spec: &SweepSpec, sw: &ClaimSweep, variant: usize) -> Vec<Recheck> {
    let settings = SectionSettings { transient_periods: LONG_TRANSIENT, ..spec.settings };
    let long = SweepSpec { settings, ..spec.clone() };
    sw.points
        .iter()
        .filter(|p| p.section.outcome.label() == "ok" && p.section.period != Some(1))
        .map(|p| Recheck { variant, value: p.value, period: long.eval(p.value).period })
        .collect()
}

fn sweep(spec: &SweepSpec) -> ClaimSweep {
    let never = AtomicBool::new(false);
    let points = run(spec, 0..spec.values.len(), 0, &never, &|| {});
    let mut located = locate(spec, &points, Feature::StickOnset, LOCATE_TOL);
    located.extend(locate(spec, &points, Feature::PeriodChange, LOCATE_TOL));
    ClaimSweep { points, located }
}

fn summary(m: &Model) -> Result<Summary, StudyError> {
    let t = crate::ode::run(m).map_err(|e| {
        StudyError::sim(format!("`{}` ({:?} normal force)", m.name(), m.normal_force()), e)
    })?;
    Ok(Summary::of(&t))
}

/// Run every sweep and run of the claims.
pub fn claims(inp: &ClaimsInputs) -> Result<ClaimsStudy, StudyError> {
    let pair = |s: &[SweepSpec; 2]| [sweep(&s[0]), sweep(&s[1])];
    let mut runs = vec![];
    for (scene, rigid, paper) in &inp.runs {
        runs.push(ClaimRun {
            scene: scene.clone(),
            rigid: summary(rigid)?,
            paper: summary(paper)?,
        });
    }
    let fig3 = pair(&inp.fig3);
    let mut long_transient = recheck(&inp.fig3[0], &fig3[0], 0);
    long_transient.extend(recheck(&inp.fig3[1], &fig3[1], 1));
    Ok(ClaimsStudy {
        fig3,
        fig3_h1: pair(&inp.fig3_h1),
        fig8: pair(&inp.fig8),
        runs,
        long_transient,
        section: inp.fig3[0].settings,
        continuation: crate::analysis::continuation::claim_study(
            CONTINUATION_RANGE.0,
            CONTINUATION_RANGE.1,
        )?,
    })
}
