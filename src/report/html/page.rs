//! The two page layouts: a run (animation, synchronised plots, tables) and a
//! generic page of figures and tables.

use std::fmt::Write;

use super::anim::{self, Frame};
use super::svg::{self, COLORS, Line};
use super::{RunPage, RunView, Table, escape, num, table_html};
use crate::model::ModelCard;
use crate::trace::{Sample, Status};

const CSS: &str = include_str!("assets/style.css");
const PLAYER_JS: &str = include_str!("assets/player.js");

fn head(title: &str) -> String {
    format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{CSS}</style></head><body>\n<h1>{}</h1>\n",
        escape(title),
        escape(title)
    )
}

/// An SVG document ready to inline in HTML: no XML prolog, no namespace
/// declaration (HTML5 knows `<svg>`).
fn inline_svg(svg: &str) -> String {
    let s = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    s.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
        .replace(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "")
}

fn figures_html(figures: &[(&str, &str)]) -> String {
    let mut s = String::new();
    for (caption, svg) in figures {
        let _ = writeln!(
            s,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            inline_svg(svg),
            escape(caption)
        );
    }
    s
}

/// A page of captioned SVG figures and tables, e.g. a sweep's or a
/// continuation's `index.html`: tables first, then the figures.
pub fn figures_page(title: &str, figures: &[(&str, &str)], tables: &[Table]) -> String {
    let mut s = head(title);
    for t in tables {
        s.push_str(&table_html(t));
    }
    s.push_str(&figures_html(figures));
    s.push_str("</body></html>\n");
    s
}

/// A page of the rendered SVG `figures` (caption, file name in `files`)
/// inlined with `tables`: a sweep's, a continuation's or a basin map's
/// `index.html`.
pub fn figures_index(
    title: &str,
    figures: &[(&str, &str)],
    files: &crate::report::files::Files,
    tables: &[Table],
) -> Result<String, crate::error::OutputError> {
    let figs = figures
        .iter()
        .map(|(caption, name)| Ok((*caption, files.text(name)?)))
        .collect::<Result<Vec<_>, crate::error::OutputError>>()?;
    Ok(figures_page(title, &figs, tables))
}

/// The earliest and the latest sample time over all runs.
fn time_range(runs: &[RunView]) -> (f64, f64) {
    let samples = || runs.iter().flat_map(|r| r.trace.samples.iter().map(|s| s.t_s));
    let lo = samples().fold(f64::INFINITY, f64::min);
    let hi = samples().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() && hi > lo { (lo, hi) } else { (0.0, 1.0) }
}

/// `f` over every sample of a run (the plots thin to two points per pixel
/// column, so they use the full trace rather than the animation's frames).
fn points(r: &RunView, f: &dyn Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    r.trace.samples.iter().map(|s| (s.t_s, f(s))).collect()
}

/// One line per run of `f`; the ghosts dashed so that lines that agree stay
/// visible.
fn lines(runs: &[RunView], f: fn(&Sample) -> f64) -> Vec<Line> {
    runs.iter()
        .enumerate()
        .map(|(i, r)| Line {
            name: r.label.to_string(),
            color: COLORS[i % COLORS.len()],
            dash: if i == 0 { "" } else { "5 3" },
            points: points(r, &f),
        })
        .collect()
}

fn plots(runs: &[RunView]) -> String {
    let t = time_range(runs);
    let mut energy = vec![];
    for (i, r) in runs.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let e0 = r.trace.samples.first().map_or(0.0, Sample::mechanical_energy_j);
        let line = |name: &str, dash, f: &dyn Fn(&Sample) -> f64| Line {
            name: format!("{} {name}", r.label),
            color: c,
            dash,
            points: points(r, f),
        };
        energy.push(line("E − E(0)", "", &|s| s.mechanical_energy_j() - e0));
        energy.push(line("motor work", "6 3", &|s| s.motor_work_j));
        energy.push(line("losses", "2 2", &|s| s.damper_loss_j + s.friction_loss_j));
    }
    let rows: Vec<(&str, _)> = runs.iter().map(|r| (r.label, r.trace.phases())).collect();
    [
        svg::line_plot(
            "pendulum angle θ (from the upright)",
            "θ [rad]",
            t,
            &lines(runs, |s| s.theta_rad),
        ),
        svg::line_plot("capsule displacement x", "x [m]", t, &lines(runs, |s| s.x_m)),
        svg::mode_strip(t, &rows),
        svg::line_plot("normal force N", "N [N]", t, &lines(runs, |s| s.normal_force_n)),
        svg::line_plot(
            "friction on the capsule F (+x)",
            "F [N]",
            t,
            &lines(runs, |s| s.friction_force_n),
        ),
        svg::line_plot("energy: ΔE + losses = motor work", "[J]", t, &energy),
    ]
    .concat()
}

fn player(robot: &ModelCard, runs: &[RunView], t: (f64, f64), fps: f64) -> String {
    let mut legend = String::new();
    for (i, r) in runs.iter().enumerate() {
        let how = if i == 0 { "solid" } else { "ghost" };
        let _ = write!(
            legend,
            "<span style=\"color:{}\">■ {} ({how})</span> ",
            COLORS[i % COLORS.len()],
            escape(r.label)
        );
    }
    format!(
        "<section id=\"player\"><canvas id=\"robot\" width=\"900\" height=\"440\"></canvas>\n<div class=\"controls\"><button id=\"play\" type=\"button\">▶ play</button> <input id=\"scrub\" type=\"range\" min=\"{}\" max=\"{}\" step=\"any\" value=\"{}\" aria-label=\"time\"> <label>speed <select id=\"speed\"><option value=\"0.1\">0.1×</option><option value=\"0.25\">0.25×</option><option value=\"0.5\">0.5×</option><option value=\"1\" selected>1×</option><option value=\"2\">2×</option><option value=\"5\">5×</option><option value=\"10\">10×</option></select></label> <output id=\"time\">t = {} s</output></div>\n<p class=\"note\">{legend}<br>Drawn from the trace at {} frames per second of robot time (interpolated between frames). Cart position x, rod length l = {} m and angle θ (ball at x − l sin θ, l cos θ above the pivot) are the model's; the shell outline and the pivot's height are schematic. The arc at the pivot is the spring's deflection from the upright (label: the spring torque kθ). Arrows at the contact: normal force N (scaled by (M+m)g) and friction F (scaled by the largest |F| of the run). The patch under the shell shows the contact mode: stick grey, slip+ green, slip− red.</p></section>\n",
        num(t.0, 10),
        num(t.1, 10),
        num(t.0, 10),
        num(t.0, 4),
        num(fps, 4),
        num(robot.physical.l_m, 6)
    )
}

fn summary_table(runs: &[RunView]) -> Table {
    let mut header = vec!["".to_string()];
    header.extend(runs.iter().map(|r| r.label.to_string()));
    let metric = |name: &str, f: &dyn Fn(&RunView) -> String| {
        let mut row = vec![name.to_string()];
        row.extend(runs.iter().map(f));
        row
    };
    Table {
        caption: "Summary (summary.json)".into(),
        header,
        rows: vec![
            metric("status", &|r| match r.summary.status {
                Status::Ok => "ok".into(),
                Status::Liftoff => {
                    format!("lift-off at {} s", num(r.summary.liftoff_t_s.unwrap_or(f64::NAN), 9))
                }
            }),
            metric("duration [s]", &|r| num(r.summary.duration_s, 6)),
            metric("final x [m]", &|r| num(r.summary.final_x_m, 6)),
            metric("final θ [rad]", &|r| num(r.summary.final_theta_rad, 6)),
            metric("avg velocity, last 20 % [m/s]", &|r| num(r.summary.avg_velocity_m_s, 6)),
            metric("stick time [s]", &|r| num(r.summary.stick_time_s, 6)),
            metric("stick phases", &|r| r.summary.n_stick_phases.to_string()),
            metric("reversals", &|r| r.summary.n_reversals.to_string()),
            metric("mode switches", &|r| r.summary.n_switches.to_string()),
            metric("min N [N]", &|r| num(r.summary.min_normal_force_n, 6)),
            metric("energy input ∫Tθ̇ [J]", &|r| num(r.summary.energy_input_j, 6)),
            metric("energy balance residual", &|r| num(r.summary.energy_residual_rel, 3)),
        ],
    }
}

fn parameter_tables(robot: &ModelCard) -> [Table; 2] {
    let (p, d, f) = (&robot.physical, &robot.params, &robot.friction);
    let row = |k: &str, v: f64, u: &str| vec![k.to_string(), num(v, 8), u.to_string()];
    let header = vec!["key".to_string(), "value".into(), "unit".into()];
    let si = Table {
        caption: "Parameters (SI)".into(),
        header: header.clone(),
        rows: vec![
            row("M (shell + cart)", p.big_m_kg, "kg"),
            row("m (ball)", p.m_kg, "kg"),
            row("l (rod)", p.l_m, "m"),
            row("g", p.g_m_s2, "m/s²"),
            row("k (spring)", p.k_nm_per_rad, "N·m/rad"),
            row("c (damper)", p.c_nms_per_rad, "N·m·s/rad"),
            row("A (torque amplitude)", p.a_nm, "N·m"),
            row("Ω (torque frequency)", p.omega_rad_s, "rad/s"),
            row("μ static forward", f.static_fwd, ""),
            row("μ static backward", f.static_bwd, ""),
            row("μ kinetic forward", f.kinetic_fwd, ""),
            row("μ kinetic backward", f.kinetic_bwd, ""),
            vec!["normal force".into(), robot.normal_force.clone(), "".into()],
            row("input period", robot.period_s.unwrap_or(f64::NAN), "s"),
        ],
    };
    let dl = Table {
        caption: "Parameters (dimensionless)".into(),
        header,
        rows: vec![
            row("λ = M/m", d.lambda, ""),
            row("ρ = k/(m g l)", d.rho, ""),
            row("v = c ω_n/(m g l)", d.v, ""),
            row("h = A/(m g l)", d.h, ""),
            row("ω = Ω/ω_n", d.omega, ""),
        ],
    };
    [si, dl]
}

/// A run's page: the animation of every run (the first solid, the others
/// ghosts over it), plots of θ, x, the contact mode, the forces and the
/// energy with a cursor that follows the animation, the summary and the
/// parameters, then `page.tables` and `page.figures`.
pub fn run_page(page: &RunPage) -> String {
    let t = time_range(page.runs);
    let fps = anim::frame_rate(t.1 - t.0);
    let frames: Vec<Vec<Frame>> = page.runs.iter().map(|r| anim::frames(r.trace, fps)).collect();
    let mut s = head(page.title);
    if let Some((text, href)) = page.back {
        let _ = write!(s, "<p><a href=\"{}\">{}</a></p>", escape(href), escape(text));
    }
    let _ = writeln!(s, "<p>{}</p>", escape(&page.robot.description));
    s.push_str(&player(page.robot, page.runs, t, fps));
    let _ = writeln!(s, "<section id=\"plots\">{}</section>", plots(page.runs));
    s.push_str(&table_html(&summary_table(page.runs)));
    for tb in parameter_tables(page.robot).iter().chain(page.tables) {
        s.push_str(&table_html(tb));
    }
    s.push_str(&figures_html(page.figures));
    let data = anim::data_json(page.robot, page.runs, &frames, fps);
    let _ = write!(
        s,
        "<script type=\"application/json\" id=\"capsim-data\">{data}</script>\n<script>{PLAYER_JS}</script>\n</body></html>\n"
    );
    s
}
