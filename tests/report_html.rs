//! The HTML renderers of src/report/html/ on hand-made results: no
//! simulation, only the renderer (the summary of the hand-made trace is made
//! here, outside src/report/, which only renders).

use capsim::model::{Dimensionless, Friction, Mode, ModelCard, Physical};
use capsim::report::html::{RunPage, RunView, Table, figures_page, num, run_page};
use capsim::trace::{ModeSwitch, Sample, Status, Summary, Trace};

/// A pendulum swinging θ = 0.5 sin(2π t) for 2 s while the capsule creeps at
/// 1 cm/s, sampled at 100 Hz, with one stick phase from 1.0 s to 1.2 s.
fn hand_made_trace(engine: &str) -> Trace {
    let samples: Vec<Sample> = (0..=200)
        .map(|i| {
            let t = i as f64 * 0.01;
            let mode = if (1.0..1.2).contains(&t) { Mode::Stick } else { Mode::SlipPos };
            Sample {
                t_s: t,
                tau: t * 5.718,
                theta_rad: 0.5 * (std::f64::consts::TAU * t).sin(),
                theta_dot_rad_s: 0.0,
                x_m: 0.01 * t,
                x_dot_m_s: 0.01,
                x_dimless: 0.01 * t / 0.3,
                mode,
                normal_force_n: 6.25,
                friction_force_n: if mode == Mode::Stick { 0.02 } else { -0.0625 },
                torque_nm: 0.0,
                power_w: 0.0,
                kinetic_energy_j: 0.0,
                potential_energy_j: 0.0,
                spring_energy_j: 0.0,
                motor_work_j: 0.1 * t,
                damper_loss_j: 0.05 * t,
                friction_loss_j: 0.05 * t,
                abs_motor_work_j: 0.1 * t,
            }
        })
        .collect();
    Trace {
        engine: engine.into(),
        scene: "hand-made".into(),
        status: Status::Ok,
        liftoff_t_s: None,
        initial_mode: Mode::SlipPos,
        samples,
        switches: vec![
            ModeSwitch { t_s: 1.0, from: Mode::SlipPos, to: Mode::Stick },
            ModeSwitch { t_s: 1.2, from: Mode::Stick, to: Mode::SlipPos },
        ],
        engine_stats: serde_json::Value::Null,
        exact: Default::default(),
    }
}

fn robot() -> ModelCard {
    ModelCard {
        scene: "hand-made".into(),
        description: "a <hand-made> trace".into(),
        physical: Physical::default(),
        params: Dimensionless::default(),
        friction: Friction::isotropic(0.01),
        normal_force: "rigid".into(),
        period_s: Some(1.0),
    }
}

fn data_of(page: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"capsim-data\">";
    let start = page.find(open).map(|i| i + open.len()).unwrap_or(0);
    let end = page[start..].find("</script>").map_or(start, |i| start + i);
    serde_json::from_str(&page[start..end]).unwrap_or(serde_json::Value::Null)
}

#[test]
fn a_run_page_is_self_contained_and_carries_the_trace() {
    let (a, b) = (hand_made_trace("ode"), hand_made_trace("rapier"));
    let (sa, sb) = (Summary::of(&a), Summary::of(&b));
    let runs = [
        RunView { label: "ode", trace: &a, summary: &sa },
        RunView { label: "rapier", trace: &b, summary: &sb },
    ];
    let r = robot();
    let page = run_page(&RunPage {
        title: "hand-made",
        runs: &runs,
        robot: &r,
        figures: &[],
        tables: &[],
        back: None,
    });
    assert!(page.starts_with("<!doctype html>"));
    // Self-contained: nothing is fetched, not even a namespace URL is written.
    for needle in ["http://", "https://", "<script src", "<link", "@import", "url("] {
        assert!(!page.contains(needle), "the page contains {needle:?}");
    }
    assert!(page.contains("a &lt;hand-made&gt; trace"), "text is escaped");
    // The player's data: 2 s at 30 frames/s = 61 frames per run, θ as in the trace.
    let d = data_of(&page);
    let runs = d["runs"].as_array().map_or(0, |r| r.len());
    assert_eq!(runs, 2);
    let th = d["runs"][0]["th"].as_array().cloned().unwrap_or_default();
    assert_eq!(th.len(), 61);
    // Frame 3 is t = 0.1 s, a sample instant: θ = 0.5 sin(0.2π), written with 6
    // significant digits (relative rounding error at most 5e-6).
    let want = 0.5 * (std::f64::consts::TAU * 0.1).sin();
    let got = th[3].as_f64().unwrap_or(f64::NAN);
    assert!((got - want).abs() <= 5e-6 * want.abs(), "{got} vs {want}");
    assert_eq!(d["runs"][0]["mode"][33], 0, "t = 1.1 s is in the stick phase");
    assert_eq!(d["runs"][0]["phases"].as_array().map_or(0, |p| p.len()), 3);
    assert_eq!(d["l"].as_f64(), Some(r.physical.l_m));
    // Six plots (θ, x, mode, N, F, energy), each with a cursor; the summary's final x.
    assert_eq!(page.matches("<svg class=\"plot\"").count(), 6);
    assert_eq!(page.matches("class=\"cursor\"").count(), 6);
    assert!(page.contains(&num(sa.final_x_m, 6)));
}

#[test]
fn a_figures_page_inlines_svg_without_its_namespace_and_links_cells() {
    let svg = "<?xml version=\"1.0\"?>\n<svg width=\"10\" height=\"10\" xmlns=\"http://www.w3.org/2000/svg\"><rect width=\"5\" height=\"5\"/></svg>";
    let t = Table {
        caption: "cases".into(),
        header: vec!["case".into()],
        rows: vec![vec!["[a](a/report.html)".into()]],
    };
    let page = figures_page("sweep", &[("bifurcation", svg)], &[t]);
    assert!(!page.contains("http://") && !page.contains("<?xml"));
    assert!(page.contains("<svg width=\"10\" height=\"10\"><rect"));
    assert!(page.contains("<figcaption>bifurcation</figcaption>"));
    assert!(page.contains("<a href=\"a/report.html\">a</a>"));
}
