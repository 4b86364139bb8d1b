//! How far one trace is from a reference trace sampled at the same instants.

use serde::Serialize;

use crate::model::Mode;
use crate::trace::{ModeSwitch, Summary, Trace};

/// A switch of one trace with no partner of the same kind in the other.
#[derive(Debug, Clone, Serialize)]
pub struct Unmatched {
    /// Instant of the switch, s.
    pub t_s: f64,
    /// Contact mode before the switch.
    pub from: Mode,
    /// Contact mode after the switch.
    pub to: Mode,
}

/// How far one trace (`other`) is from a reference trace over their common samples.
#[derive(Debug, Clone, Serialize)]
pub struct Metrics {
    /// Number of common samples compared.
    pub n_samples: usize,
    /// Instant of the last common sample, s.
    pub t_end_s: f64,
    /// Largest |θ_other − θ_ref| over the common samples, rad.
    pub max_theta_rad: f64,
    /// RMS of θ_other − θ_ref over the common samples, rad.
    pub rms_theta_rad: f64,
    /// Largest |θ̇_other − θ̇_ref| over the common samples, rad/s.
    pub max_theta_dot_rad_s: f64,
    /// RMS of θ̇_other − θ̇_ref over the common samples, rad/s.
    pub rms_theta_dot_rad_s: f64,
    /// Largest |x_other − x_ref| over the common samples, m.
    pub max_x_m: f64,
    /// RMS of x_other − x_ref over the common samples, m.
    pub rms_x_m: f64,
    /// Largest |ẋ_other − ẋ_ref| over the common samples, m/s.
    pub max_x_dot_m_s: f64,
    /// RMS of ẋ_other − ẋ_ref over the common samples, m/s.
    pub rms_x_dot_m_s: f64,
    /// Reference x at the last common sample, x_ref(T), m.
    pub final_x_ref_m: f64,
    /// Other trace's x at the last common sample, m.
    pub final_x_m: f64,
    /// |x_ref(T) − x_other(T)| at the last common sample, m.
    pub final_x_abs_m: f64,
    /// |Δx(T)| / max(|x_ref(T)|, 1e-12 m).
    pub final_x_rel: f64,
    /// Reference average velocity over the last 20 % of its run, m/s.
    pub avg_velocity_ref_m_s: f64,
    /// |difference| of the two traces' average velocities (last 20 % of the run), m/s.
    pub avg_velocity_abs_m_s: f64,
    /// Fraction of samples in the same contact mode.
    pub mode_agreement: f64,
    /// Number of mode switches in the reference trace.
    pub switches_ref: usize,
    /// Number of mode switches in the other trace.
    pub switches_other: usize,
    /// Reference switches paired with a same-kind switch of the other trace
    /// within the match window.
    pub switches_matched: usize,
    /// Largest |t_other − t_ref| over matched switch pairs, s (0 if none).
    pub switch_offset_max_s: f64,
    /// Median |t_other − t_ref| over matched switch pairs, s (0 if none).
    pub switch_offset_median_s: f64,
    /// Stick phases of the reference trace.
    pub stick_phases_ref: usize,
    /// Stick phases of the other trace.
    pub stick_phases_other: usize,
    /// |difference| of the stick-phase counts / max(reference, 1).
    pub stick_phases_rel: f64,
    /// Slip reversals (slip± → slip∓, with or without a stick phase
    /// between) of the reference trace.
    pub reversals_ref: usize,
    /// Slip reversals of the other trace.
    pub reversals_other: usize,
    /// |difference| of the reversal counts / max(reference, 1).
    pub reversals_rel: f64,
    /// Time spent in stick by the reference trace, s.
    pub stick_time_ref_s: f64,
    /// Time spent in stick by the other trace, s.
    pub stick_time_other_s: f64,
    /// |difference| of the stick times / max(reference, 1 % of the run).
    pub stick_time_rel: f64,
    /// Number of reference switches with no partner in the other trace.
    pub n_unmatched_ref: usize,
    /// Number of other-trace switches with no partner in the reference.
    pub n_unmatched_other: usize,
    /// Unmatched reference switches: at most 20, earliest first.
    pub unmatched_ref: Vec<Unmatched>,
    /// Unmatched other-trace switches: at most 20, earliest first.
    pub unmatched_other: Vec<Unmatched>,
    /// Reference motor work ∫ T θ̇ dt up to the last common sample, J.
    pub energy_input_ref_j: f64,
    /// |difference| of the two traces' motor work at the last common sample, J.
    pub energy_input_abs_j: f64,
    /// energy_input_abs_j / the reference's ∫ |T θ̇| dt (dimensionless).
    pub energy_input_rel: f64,
    /// Smallest normal force the reference engine saw, N.
    pub min_normal_ref_n: f64,
    /// Smallest normal force the other engine saw, N.
    pub min_normal_other_n: f64,
    /// The other trace's energy-balance residual |W − ΔE − D − F| / scale (dimensionless).
    pub energy_residual_other_rel: f64,
    /// Error growth: per window of the run, (window end s, max |Δθ| rad in it, |Δx| m at its end).
    pub error_growth: Vec<(f64, f64, f64)>,
}

impl Metrics {
    /// The names of the numeric metrics (the number keys of metrics.json),
    /// which tolerances may name.
    pub const NAMES: &'static [&'static str] = &[
        "n_samples",
        "t_end_s",
        "max_theta_rad",
        "rms_theta_rad",
        "max_theta_dot_rad_s",
        "rms_theta_dot_rad_s",
        "max_x_m",
        "rms_x_m",
        "max_x_dot_m_s",
        "rms_x_dot_m_s",
        "final_x_ref_m",
        "final_x_m",
        "final_x_abs_m",
        "final_x_rel",
        "avg_velocity_ref_m_s",
        "avg_velocity_abs_m_s",
        "mode_agreement",
        "switches_ref",
        "switches_other",
        "switches_matched",
        "switch_offset_max_s",
        "switch_offset_median_s",
        "stick_phases_ref",
        "stick_phases_other",
        "stick_phases_rel",
        "reversals_ref",
        "reversals_other",
        "reversals_rel",
        "stick_time_ref_s",
        "stick_time_other_s",
        "stick_time_rel",
        "n_unmatched_ref",
        "n_unmatched_other",
        "energy_input_ref_j",
        "energy_input_abs_j",
        "energy_input_rel",
        "min_normal_ref_n",
        "min_normal_other_n",
        "energy_residual_other_rel",
    ];

    /// A metric by its JSON name, for tolerance checks.
    pub fn get(&self, name: &str) -> Option<f64> {
        let v = serde_json::to_value(self).ok()?;
        v.get(name)?.as_f64()
    }
}

/// Compare `other` with `reference` on their common samples (same instants).
pub fn compare(reference: &Trace, other: &Trace, match_window_s: f64) -> Metrics {
    let n = reference.samples.len().min(other.samples.len());
    let (a, b) = (&reference.samples[..n], &other.samples[..n]);
    let mut acc = [(0.0f64, 0.0f64); 4];
    let mut same_mode = 0usize;
    for (p, q) in a.iter().zip(b) {
        debug_assert!((p.t_s - q.t_s).abs() < 1e-9, "samples at different instants");
        let d = [
            p.theta_rad - q.theta_rad,
            p.theta_dot_rad_s - q.theta_dot_rad_s,
            p.x_m - q.x_m,
            p.x_dot_m_s - q.x_dot_m_s,
        ];
        for (k, e) in d.iter().enumerate() {
            acc[k].0 = acc[k].0.max(e.abs());
            acc[k].1 += e * e;
        }
        same_mode += usize::from(p.mode == q.mode);
    }
    let rms = |s: f64| (s / n.max(1) as f64).sqrt();
    let (ra, rb) = (Summary::of(reference), Summary::of(other));
    let (la, lb) = (a[n - 1], b[n - 1]);
    let (matched, offsets, un_a, un_b) =
        match_switches(&reference.switches, &other.switches, match_window_s);
    let mut sorted = offsets.clone();
    sorted.sort_by(f64::total_cmp);
    Metrics {
        n_samples: n,
        t_end_s: la.t_s,
        max_theta_rad: acc[0].0,
        rms_theta_rad: rms(acc[0].1),
        max_theta_dot_rad_s: acc[1].0,
        rms_theta_dot_rad_s: rms(acc[1].1),
        max_x_m: acc[2].0,
        rms_x_m: rms(acc[2].1),
        max_x_dot_m_s: acc[3].0,
        rms_x_dot_m_s: rms(acc[3].1),
        final_x_ref_m: la.x_m,
        final_x_m: lb.x_m,
        final_x_abs_m: (la.x_m - lb.x_m).abs(),
        final_x_rel: (la.x_m - lb.x_m).abs() / la.x_m.abs().max(1e-12),
        avg_velocity_ref_m_s: ra.avg_velocity_m_s,
        avg_velocity_abs_m_s: (ra.avg_velocity_m_s - rb.avg_velocity_m_s).abs(),
        mode_agreement: same_mode as f64 / n.max(1) as f64,
        switches_ref: reference.switches.len(),
        switches_other: other.switches.len(),
        switches_matched: matched,
        switch_offset_max_s: sorted.last().copied().unwrap_or(0.0),
        switch_offset_median_s: sorted.get(sorted.len() / 2).copied().unwrap_or(0.0),
        stick_phases_ref: ra.n_stick_phases,
        stick_phases_other: rb.n_stick_phases,
        stick_phases_rel: count_rel(ra.n_stick_phases, rb.n_stick_phases),
        reversals_ref: ra.n_reversals,
        reversals_other: rb.n_reversals,
        reversals_rel: count_rel(ra.n_reversals, rb.n_reversals),
        stick_time_ref_s: ra.stick_time_s,
        stick_time_other_s: rb.stick_time_s,
        stick_time_rel: (ra.stick_time_s - rb.stick_time_s).abs()
            / ra.stick_time_s.max(0.01 * la.t_s).max(f64::MIN_POSITIVE),
        n_unmatched_ref: un_a.len(),
        n_unmatched_other: un_b.len(),
        unmatched_ref: un_a.into_iter().take(20).collect(),
        unmatched_other: un_b.into_iter().take(20).collect(),
        energy_input_ref_j: la.motor_work_j,
        energy_input_abs_j: (la.motor_work_j - lb.motor_work_j).abs(),
        energy_input_rel: (la.motor_work_j - lb.motor_work_j).abs()
            / la.abs_motor_work_j.max(f64::MIN_POSITIVE),
        min_normal_ref_n: ra.min_normal_force_n,
        min_normal_other_n: rb.min_normal_force_n,
        energy_residual_other_rel: rb.energy_residual_rel,
        error_growth: growth(a, b, 10),
    }
}

/// |a − b| / max(a, 1): a count's relative difference (one phase on a case
/// with none counts as 100 %).
fn count_rel(a: usize, b: usize) -> f64 {
    a.abs_diff(b) as f64 / a.max(1) as f64
}

/// Split the run into `windows` equal parts: max |Δθ| in each, |Δx| at its end.
fn growth(
    a: &[crate::trace::Sample],
    b: &[crate::trace::Sample],
    windows: usize,
) -> Vec<(f64, f64, f64)> {
    let n = a.len();
    (0..windows)
        .filter_map(|w| {
            let (lo, hi) = (w * n / windows, ((w + 1) * n / windows).min(n));
            (hi > lo).then(|| {
                let th =
                    (lo..hi).map(|i| (a[i].theta_rad - b[i].theta_rad).abs()).fold(0.0, f64::max);
                (a[hi - 1].t_s, th, (a[hi - 1].x_m - b[hi - 1].x_m).abs())
            })
        })
        .collect()
}

/// Pair switches of the same kind (from → to) in time order, each within
/// `window` of its partner. Returns (matched, |offsets|, unmatched a, unmatched b).
fn match_switches(
    a: &[ModeSwitch],
    b: &[ModeSwitch],
    window: f64,
) -> (usize, Vec<f64>, Vec<Unmatched>, Vec<Unmatched>) {
    let mut used = vec![false; b.len()];
    let mut offsets = Vec::new();
    let mut un_a = Vec::new();
    let mut start = 0usize;
    for s in a {
        while start < b.len() && b[start].t_s < s.t_s - window {
            start += 1;
        }
        let best = (start..b.len())
            .take_while(|&j| b[j].t_s <= s.t_s + window)
            .filter(|&j| !used[j] && b[j].from == s.from && b[j].to == s.to)
            .min_by(|&i, &j| (b[i].t_s - s.t_s).abs().total_cmp(&(b[j].t_s - s.t_s).abs()));
        match best {
            Some(j) => {
                used[j] = true;
                offsets.push((b[j].t_s - s.t_s).abs());
            }
            None => un_a.push(Unmatched { t_s: s.t_s, from: s.from, to: s.to }),
        }
    }
    let un_b: Vec<Unmatched> = b
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(s, _)| Unmatched { t_s: s.t_s, from: s.from, to: s.to })
        .collect();
    (offsets.len(), offsets, un_a, un_b)
}

#[cfg(test)]
mod names_tests {
    /// `Metrics::NAMES` is exactly the number keys a comparison serialises.
    #[test]
    fn the_metric_names_are_the_number_keys_of_metrics_json() {
        let model =
            crate::scene::load("paper-fig6-rho0.9", &["run.duration_periods=2".into()]).unwrap();
        let t = crate::ode::run(&model).unwrap();
        let m = super::compare(&t, &t, 0.1);
        let v = serde_json::to_value(&m).unwrap();
        let mut keys: Vec<&str> = v
            .as_object()
            .unwrap()
            .iter()
            .filter(|(_, x)| x.is_number() || x.is_null())
            .map(|(k, _)| k.as_str())
            .collect();
        let mut names = super::Metrics::NAMES.to_vec();
        keys.sort_unstable();
        names.sort_unstable();
        assert_eq!(keys, names);
    }
}
