//! The animation's data: each trace resampled at a fixed frame rate of robot
//! time, written as compact JSON for the page's player.
//!
//! Why a fixed rate: the page must stay small for long runs. At 30 frames per
//! second of robot time a 100-period run of `paper-fig6-rho0.9` (110 s) is
//! 3300 frames per engine; the player interpolates between frames, so slow
//! motion stays smooth. Mode switches are not decimated: the exact switch list
//! travels with the frames and draws the mode strip.

use std::fmt::Write;

use super::{Robot, RunView, num};
use crate::model::Mode;
use crate::trace::{Sample, Trace};

/// Frames per second of robot time (not of wall time): the animation's and
/// the plots' sampling rate.
pub const FRAME_RATE_HZ: f64 = 30.0;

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
    /// Mechanical energy (kinetic + gravity + spring), J.
    pub energy_j: f64,
    /// ∫ T θ̇ dt, J.
    pub motor_work_j: f64,
    /// Damper + friction losses, J.
    pub losses_j: f64,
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
        energy_j: l(Sample::mechanical_energy_j),
        motor_work_j: l(|s| s.motor_work_j),
        losses_j: l(|s| s.damper_loss_j + s.friction_loss_j),
    }
}

/// `trace` at t0, t0 + 1/fps, … up to its last sample (which is always the
/// last frame's source).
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
pub fn data_json(robot: &Robot, runs: &[RunView], frames: &[Vec<Frame>]) -> String {
    let p = &robot.physical;
    let mut s = String::from("{");
    let _ = write!(
        s,
        "\"fps\":{},\"l\":{},\"M\":{},\"m\":{},\"g\":{},\"k\":{},\"runs\":[",
        num(FRAME_RATE_HZ, 6),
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
