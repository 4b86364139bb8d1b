//! Locate, between neighbouring sweep values, where the steady state gains or
//! loses stick phases (grazing) or changes period, by bisection.

use serde::Serialize;

use super::poincare::{Section, SectionOutcome};
use super::sweep::{SweepPoint, SweepSpec};

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "kebab-case")]
/// A qualitative change of the steady state to locate along a sweep.
pub enum Feature {
    /// Stick phases appear or vanish.
    StickOnset,
    /// The period on the section changes.
    PeriodChange,
}

impl Feature {
    /// As `--locate` and its JSON spell it: `stick-onset`, `period-change`
    /// (located.csv wrote Rust's names, `StickOnset`).
    pub fn name(self) -> &'static str {
        match self {
            Feature::StickOnset => "stick-onset",
            Feature::PeriodChange => "period-change",
        }
    }
}

/// The state a feature looks at, as a label.
fn state(f: Feature, s: &Section) -> Option<String> {
    if s.outcome != SectionOutcome::Ok {
        return None;
    }
    Some(match f {
        Feature::StickOnset => {
            (if s.stick_fraction > 0.0 { "sticks" } else { "no-stick" }).to_string()
        }
        Feature::PeriodChange => s.period.map_or("none".into(), |p| format!("period-{p}")),
    })
}

#[derive(Debug, Clone, Serialize)]
/// One bracketed change of a feature between two sweep values.
pub struct Located {
    /// The feature that changes.
    pub feature: Feature,
    /// Parameter value on the `from` side of the bracket.
    pub lo: f64,
    /// Parameter value on the `to` side of the bracket.
    pub hi: f64,
    /// Midpoint of the final bracket: the estimated location.
    pub value: f64,
    /// State label below the change (e.g. `no-stick`, `period-2`).
    pub from: String,
    /// State label above the change.
    pub to: String,
    /// Number of bisection runs spent.
    pub evaluations: usize,
}

/// Bisect every change of `feature` between neighbours to `tol` in the parameter.
pub fn locate(spec: &SweepSpec, points: &[SweepPoint], feature: Feature, tol: f64) -> Vec<Located> {
    locate_until(spec, points, feature, tol, &std::sync::atomic::AtomicBool::new(false))
}

/// [`locate`], stopped once `cancel` is set (a signal): what it returns
/// then is incomplete, and the caller drops it.
pub fn locate_until(
    spec: &SweepSpec,
    points: &[SweepPoint],
    feature: Feature,
    tol: f64,
    cancel: &std::sync::atomic::AtomicBool,
) -> Vec<Located> {
    let stopped = || cancel.load(std::sync::atomic::Ordering::Relaxed);
    let mut out = vec![];
    for w in points.windows(2) {
        if stopped() {
            break;
        }
        if w[1].index != w[0].index + 1 {
            continue;
        }
        let (Some(sa), Some(sb)) = (state(feature, &w[0].section), state(feature, &w[1].section))
        else {
            continue;
        };
        if sa == sb {
            continue;
        }
        let (mut lo, mut hi) = (w[0].value, w[1].value);
        let mut n = 0;
        while (hi - lo).abs() > tol && n < 60 && !stopped() {
            let mid = 0.5 * (lo + hi);
            n += 1;
            match state(feature, &spec.eval_point_until(mid, None, cancel)) {
                Some(s) if s == sa => lo = mid,
                _ => hi = mid,
            }
        }
        out.push(Located {
            feature,
            lo,
            hi,
            value: 0.5 * (lo + hi),
            from: sa,
            to: sb,
            evaluations: n,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::Feature;
    use clap::ValueEnum;

    /// One spelling: the flag's, the JSON's and the name located.csv writes.
    #[test]
    fn a_feature_has_one_name() {
        for f in Feature::value_variants() {
            let flag = f.to_possible_value().unwrap();
            assert_eq!(flag.get_name(), f.name());
            assert_eq!(serde_json::to_value(f).unwrap(), f.name());
        }
    }
}
