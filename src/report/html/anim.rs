//! The animation's data: each trace resampled at a fixed frame rate of robot
//! time, written as compact JSON for the page's player.
//!
//! Why a fixed rate: the page must stay small for long runs. At 30 frames per
//! second of robot time a 100-period run of `paper-fig6-rho0.9` (110 s) is
//! 3300 frames per engine; the player interpolates between frames, so slow
//! motion stays smooth; a run longer than [`MAX_FRAMES`] frames at that rate
//! is drawn at fewer a second. The switch list travels with the frames and
//! draws the mode strip (exact up to the CLI's `HTML_MAX_SWITCHES`, then the
//! kept samples' modes).

use std::fmt::Write;

use super::{RunView, num};
use crate::model::Mode;
use crate::model::ModelCard;
use crate::trace::{Sample, Trace};

/// Frames per second of robot time (not of wall time): the animation's and
/// the plots' sampling rate.
pub const FRAME_RATE_HZ: f64 = 30.0;

/// Most frames of a run: 11 minutes of robot time at [`FRAME_RATE_HZ`].
/// A longer run is drawn at fewer frames a second, so that the page and
/// the memory that makes it stay flat in the run's length (1e7 periods at
/// 30 a second were 3e8 frames, ~25 GB).
pub const MAX_FRAMES: f64 = 20_000.0;

/// The frame rate (per second of robot time) for runs spanning `span_s`:
/// [`FRAME_RATE_HZ`], or fewer when that would pass [`MAX_FRAMES`].
pub fn frame_rate(span_s: f64) -> f64 {
    if span_s * FRAME_RATE_HZ <= MAX_FRAMES { FRAME_RATE_HZ } else { MAX_FRAMES / span_s }
}

/// One frame: a trace linearly interpolated at `t_s`, the mode of the sample
/// at or before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Robot time, s.
    pub t_s: f64,
    /// Pendulum angle from the upright, rad.
    pub theta_rad: f64,
    /// Cart (and capsule) position, m.
    pub x_m: f64,
    /// Contact mode.
    pub mode: Mode,
    /// Normal force on the capsule, N.
    pub normal_force_n: f64,
    /// Friction on the capsule along +x, N.
    pub friction_force_n: f64,
}

fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + (b - a) * w
}

fn frame(a: &Sample, b: &Sample, t: f64) -> Frame {
    let w = if b.t_s > a.t_s { ((t - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0) } else { 0.0 };
    let l = |f: fn(&Sample) -> f64| lerp(f(a), f(b), w);
    Frame {
        t_s: t,
        theta_rad: l(|s| s.theta_rad),
        x_m: l(|s| s.x_m),
        mode: a.mode,
        normal_force_n: l(|s| s.normal_force_n),
        friction_force_n: l(|s| s.friction_force_n),
    }
}

/// `trace` at t0, t0 + 1/fps, …, and at its last sample when that falls
/// between two frame times (a run that stops at lift-off keeps its end).
pub fn frames(trace: &Trace, fps: f64) -> Vec<Frame> {
    let s = &trace.samples;
    let (Some(first), Some(last)) = (s.first(), s.last()) else { return vec![] };
    let n = ((last.t_s - first.t_s) * fps).floor().max(0.0) as usize + 1;
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    for i in 0..n {
        let t = first.t_s + i as f64 / fps;
        while j + 1 < s.len() && s[j + 1].t_s <= t {
            j += 1;
        }
        out.push(frame(&s[j], &s[(j + 1).min(s.len() - 1)], t));
    }
    if out.last().is_some_and(|f| last.t_s > f.t_s) {
        out.push(frame(last, last, last.t_s));
    }
    out
}

fn mode_code(m: Mode) -> u8 {
    match m {
        Mode::Stick => 0,
        Mode::SlipPos => 1,
        Mode::SlipNeg => 2,
    }
}

fn array(out: &mut String, key: &str, v: impl Iterator<Item = String>) {
    let _ = write!(out, "\"{key}\":[");
    for (i, x) in v.enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&x);
    }
    out.push_str("],");
}

/// One engine's frames as a JSON object (columns, not rows, to stay small).
fn run_json(label: &str, trace: &Trace, fr: &[Frame]) -> String {
    let mut s = String::from("{");
    let _ = write!(s, "\"label\":{},", serde_json::Value::from(label));
    let _ = write!(s, "\"t0\":{},", num(fr.first().map_or(0.0, |f| f.t_s), 10));
    let liftoff = trace.liftoff_t_s.map_or("null".into(), |t| num(t, 10));
    let _ = write!(s, "\"liftoff_t_s\":{liftoff},");
    // The last frame may be the trace's end rather than t0 + (n − 1)/fps.
    let _ = write!(s, "\"t_end\":{},", num(fr.last().map_or(0.0, |f| f.t_s), 10));
    array(&mut s, "th", fr.iter().map(|f| num(f.theta_rad, 6)));
    array(&mut s, "x", fr.iter().map(|f| num(f.x_m, 7)));
    array(&mut s, "mode", fr.iter().map(|f| mode_code(f.mode).to_string()));
    array(&mut s, "N", fr.iter().map(|f| num(f.normal_force_n, 4)));
    array(&mut s, "F", fr.iter().map(|f| num(f.friction_force_n, 4)));
    let phases = trace.phases();
    array(
        &mut s,
        "phases",
        phases.iter().map(|p| format!("[{},{},{}]", num(p.0, 8), num(p.1, 8), mode_code(p.2))),
    );
    s.pop();
    s.push('}');
    s
}

/// The player's data: frame rate, geometry and every run's frames. Safe to
/// embed in a `<script type="application/json">` (no `<` in it).
pub fn data_json(robot: &ModelCard, runs: &[RunView], frames: &[Vec<Frame>], fps: f64) -> String {
    let p = &robot.physical;
    let mut s = String::from("{");
    let _ = write!(
        s,
        "\"fps\":{},\"l\":{},\"M\":{},\"m\":{},\"g\":{},\"k\":{},\"runs\":[",
        num(fps, 10),
        num(p.l_m, 10),
        num(p.big_m_kg, 10),
        num(p.m_kg, 10),
        num(p.g_m_s2, 10),
        num(p.k_nm_per_rad, 10)
    );
    for (i, (r, f)) in runs.iter().zip(frames).enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(&run_json(r.label, r.trace, f));
    }
    s.push_str("]}");
    s.replace('<', "\\u003c")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::Status;

    fn sample(t: f64) -> Sample {
        Sample {
            t_s: t,
            tau: t,
            theta_rad: t,
            theta_dot_rad_s: 1.0,
            x_m: 2.0 * t,
            x_dot_m_s: 2.0,
            x_dimless: t,
            mode: if t < 0.2 { Mode::SlipPos } else { Mode::SlipNeg },
            normal_force_n: 1.0,
            ..Sample::zero()
        }
    }

    #[test]
    fn frames_interpolate_at_the_frame_rate_and_keep_a_lift_off_end() {
        // Samples every 0.01 s up to a lift-off at 0.3158 s.
        let mut samples: Vec<Sample> = (0..=31).map(|i| sample(i as f64 * 0.01)).collect();
        samples.push(sample(0.3158));
        let trace = Trace {
            engine: "ode".into(),
            scene: "t".into(),
            status: Status::Liftoff,
            liftoff_t_s: Some(0.3158),
            initial_mode: Mode::SlipPos,
            samples,
            switches: vec![],
            engine_stats: serde_json::Value::Null,
            exact: Default::default(),
        };
        let f = frames(&trace, FRAME_RATE_HZ);
        // 0, 1/30, …, 9/30 = 0.3, then the end.
        assert_eq!(f.len(), 11);
        assert_eq!(f[10].t_s, 0.3158);
        // θ and x are linear in t here, so interpolation is exact to rounding.
        assert!((f[4].theta_rad - 4.0 / 30.0).abs() < 1e-15);
        assert!((f[4].x_m - 8.0 / 30.0).abs() < 1e-15);
        assert_eq!(f[7].mode, Mode::SlipNeg, "7/30 s is after the switch at 0.2 s");
    }
}
