//! Continuation outputs: `branch.csv`, `events.csv`, `bifurcation.svg`,
//! `index.html`, and the Markdown of the paper-claim study (pure functions
//! of the results).

use crate::analysis::continuation::floquet;
use crate::analysis::continuation::{Branch, ClaimStudy, ClaimVariant, EventKind};
use crate::error::OutputError;
use crate::report::files::Files;
use crate::report::plot;
use crate::trace::csv::number;

/// The files of `capsim continue`'s directory, which [`files`] makes.
pub const FILES: [&str; 4] = ["branch.csv", "events.csv", "bifurcation.svg", "index.html"];

/// Every file of `capsim continue`'s directory ([`FILES`]): the branch of `scene`
/// continued in its `param`, over the brute-force sweep's section points
/// `dots` (value, θ).
pub fn files(scene: &str, b: &Branch, dots: &[(f64, f64)]) -> Result<Files, OutputError> {
    let mut files = Files::new();
    let [branch, events, svg, index] = FILES;
    files.add(branch, branch_csv(b).map_err(OutputError::encode(branch))?);
    files.add(events, events_csv(b).map_err(OutputError::encode(events))?);
    files.add(svg, bifurcation_svg(b, dots)?);
    let table = crate::report::html::Table {
        caption: format!("events ({events})"),
        header: vec!["value".into(), "kind".into(), "detail".into()],
        rows: b
            .events
            .iter()
            .map(|e| vec![format!("{:.9}", e.value), e.kind.as_str().into(), e.detail()])
            .collect(),
    };
    let page = crate::report::html::figures_index(
        &format!("capsim continue {scene} in {}", b.param),
        &[("the branch over the brute-force sweep (stable solid, unstable dashed)", svg)],
        &files,
        &[table],
    )?;
    files.add(index, page);
    Ok(files)
}

/// `branch.csv`: one row per branch point.
pub fn branch_csv(b: &Branch) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record([
        "value",
        "period",
        "stable",
        "max_abs_multiplier",
        "mult1_re",
        "mult1_im",
        "mult2_re",
        "mult2_im",
        "mult3_re",
        "mult3_im",
        "theta_rad",
        "theta_dot_rad_s",
        "x_dot_m_s",
        "avg_velocity_m_s",
        "stick_phases_per_period",
        "event",
    ])?;
    for p in &b.points {
        let m = &p.multipliers;
        let mut row = vec![number(p.value), p.period.to_string(), p.stable.to_string()];
        row.push(number(p.max_abs_multiplier));
        for mu in m {
            row.push(number(mu.re));
            row.push(number(mu.im));
        }
        for v in [p.theta_rad, p.theta_dot_rad_s, p.x_dot_m_s, p.avg_velocity_m_s] {
            row.push(number(v));
        }
        row.push(number(p.stick_phases_per_period));
        row.push(p.event.map_or(String::new(), |e| e.as_str().to_string()));
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `events.csv`: value, kind, detail (multipliers either side).
pub fn events_csv(b: &Branch) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(vec![]);
    w.write_record(["value", "kind", "detail"])?;
    for e in &b.events {
        w.write_record([number(e.value), e.kind.as_str().to_string(), e.detail()])?;
    }
    w.into_inner().map_err(|e| e.into_error().into())
}

/// `bifurcation.svg`: θ on the section against the parameter, the branch
/// solid where stable and dashed where not, over the sweep's `dots`.
pub fn bifurcation_svg(b: &Branch, dots: &[(f64, f64)]) -> Result<String, OutputError> {
    let mut segments: Vec<(bool, Vec<(f64, f64)>)> = vec![];
    for p in &b.points {
        let q = (p.value, p.theta_rad);
        match segments.last_mut() {
            Some((s, pts)) if *s == p.stable => pts.push(q),
            Some((_, pts)) => {
                // Share the boundary point so the line has no gap.
                let last = pts.last().copied();
                segments.push((p.stable, last.into_iter().chain([q]).collect()));
            }
            None => segments.push((p.stable, vec![q])),
        }
    }
    let name = b.param.rsplit('.').next().unwrap_or(&b.param);
    let title = format!("period-{} orbit continued in {name} (theta on the section)", b.period);
    plot::branch_diagram("bifurcation.svg", &title, name, "theta [rad]", dots, &segments)
}

/// Offset in the parameter at which the claim table shows the multipliers
/// away from each event (the bracket ends themselves are 1e-9 apart).
const AWAY: f64 = 2e-3;

/// The paper-claim section: what happens near ρ = 0.7835 / 0.7839 in each
/// normal-force variant, with the multipliers either side.
pub fn claim_markdown(c: &ClaimStudy) -> String {
    let mut s = format!(
        "### Fig. 3 near rho = 0.78 ({}, h = {}): periodic-orbit continuation\n\n",
        c.scene, c.h
    );
    s.push_str(&format!("Command: `{}`\n\n", c.command));
    s.push_str(&format!(
        "| variant | event | rho | multipliers at rho - {AWAY} | at the event (before / after) | multipliers at rho + {AWAY} | stick phases |\n"
    ));
    s.push_str("|---|---|---|---|---|---|---|\n");
    for v in &c.variants {
        for e in &v.branch.events {
            let near = |x: f64| {
                v.branch
                    .points
                    .iter()
                    .min_by(|a, b| (a.value - x).abs().total_cmp(&(b.value - x).abs()))
                    .map_or(String::from("-"), |p| {
                        format!("{} (rho = {:.4})", floquet::list(&p.multipliers), p.value)
                    })
            };
            s.push_str(&format!(
                "| {} | {} | {:.9} | {} | {} / {} | {} | {} -> {} |\n",
                v.variant,
                e.kind.as_str(),
                e.value,
                near(e.value - AWAY),
                floquet::list(&e.before),
                floquet::list(&e.after),
                near(e.value + AWAY),
                e.stick_phases.0,
                e.stick_phases.1
            ));
        }
    }
    s.push('\n');
    for v in &c.variants {
        s.push_str(&variant_sentence(v));
    }
    s
}

fn variant_sentence(v: &ClaimVariant) -> String {
    let b = &v.branch;
    let all_stable = b.points.iter().all(|p| p.stable);
    let max_r = b.points.iter().map(|p| p.max_abs_multiplier).fold(0.0, f64::max);
    let smooth: Vec<&str> =
        b.events.iter().filter(|e| e.kind != EventKind::Grazing).map(|e| e.kind.as_str()).collect();
    let graz: Vec<String> = b
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Grazing)
        .map(|e| {
            format!("{:.6} ({} -> {} stick phases)", e.value, e.stick_phases.0, e.stick_phases.1)
        })
        .collect();
    let first = b.events.iter().find(|e| e.kind == EventKind::Grazing && e.stick_phases.0 == 0);
    let jump = first.map(|e| {
        let d = e
            .before
            .iter()
            .zip(&e.after)
            .map(|(x, y)| (x.re - y.re).hypot(x.im - y.im))
            .fold(0.0, f64::max);
        format!(
            " At the first stick onset (rho = {:.6}) the multipliers change by at most {d:.1e} across the event: \
             the map's Jacobian is continuous there (the slip reversal's saltation factor for X' tends to zero \
             as the reversal becomes a stick), so stability does not change.",
            e.value
        )
    });
    format!(
        "- **{}**: over rho in [{}, {}] the period-1 orbit is {} (largest |multiplier| {:.4}); \
         {}; switching-structure changes at rho = {}.{}\n",
        v.variant,
        v.from,
        v.to,
        if all_stable { "stable throughout" } else { "unstable somewhere" },
        max_r,
        if smooth.is_empty() {
            "no fold, period doubling or torus: none of the changes is a smooth bifurcation"
                .to_string()
        } else {
            format!("smooth bifurcations: {}", smooth.join(", "))
        },
        if graz.is_empty() { "none".to_string() } else { graz.join(", ") },
        jump.unwrap_or_default()
    )
}

/// What to say when a branch ends short of `to` (`Branch::ends_short_of`;
/// the CLI prints it, Python returns it as `note`; `names` are the two ends'
/// argument names, `--from`/`--to` or `from_`/`to`): it turned back (at a
/// fold, or at the period doubling a doubled branch grows from) and left
/// the range at the `--from` end.
pub fn turned_back(branch: &Branch, param: &str, to: f64, names: [&str; 2]) -> Option<String> {
    let [from_name, to_name] = names;
    let end = branch.ends_short_of(to)?;
    let turns: Vec<String> = branch
        .events
        .iter()
        .filter_map(|e| match (e.kind, e.doubled_from) {
            (_, Some(n)) => Some(format!(
                "the period doubling it grows from (period {n}) at {param} = {:.9}",
                e.value
            )),
            (EventKind::Fold, None) => Some(format!("the fold at {param} = {:.9}", e.value)),
            _ => None,
        })
        .collect();
    let at = match turns.is_empty() {
        true => String::new(),
        false => format!(" at {}", turns.join(", then ")),
    };
    Some(format!(
        "note: the branch turned back{at} and ends at {param} = {end} on the {from_name} side: \
         {to_name} {to} is not on it"
    ))
}
