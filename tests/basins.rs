//! Basins of attraction: where continuation shows two stable orbits at one
//! parameter value, the basin map finds both, and the map does not depend on
//! the number of threads.

use capsim::analysis::basins::{Axis, Identify, basins};
use capsim::analysis::continuation::{Problem, Settings};
use capsim::analysis::poincare::SectionSettings;

/// paper-fig3 at ρ = 0.9 (the scene's own value): continuing the forward
/// orbit in ρ it folds at ρ ≈ 1.0055 and comes back to 0.9 as a second,
/// backward-moving stable orbit (the system's mirror symmetry θ → −θ,
/// X → −X, τ → τ + T/2 maps one onto the other). A coarse grid of initial
/// conditions must reach both.
#[test]
fn basin_map_finds_both_stable_orbits_of_the_continuation() {
    let pr = Problem::new("paper-fig3", &[], "params.rho", 1).unwrap();
    let branch = pr.continue_branch(0.9, 1.02, &Settings::for_range(0.9, 1.02)).unwrap();
    assert!(branch.events.iter().any(|e| e.kind.as_str() == "fold"));
    let (first, last) = (&branch.points[0], branch.points.last().unwrap());
    assert_eq!((first.value, last.value), (0.9, 0.9), "the branch returns to 0.9");
    assert!(first.stable && last.stable);
    assert!(first.avg_velocity_m_s > 1e-3 && last.avg_velocity_m_s < -1e-3);

    let model = pr.model_at(0.9).unwrap();
    let theta = Axis { from: -1.2, to: 1.2, n: 5 };
    let theta_dot = Axis { from: -4.0, to: 4.0, n: 5 };
    let s = SectionSettings { transient_periods: 100, record_periods: 8, ..Default::default() };
    let b1 = basins(&model, theta, theta_dot, &s, &Identify::default(), 1).unwrap();
    let b2 = basins(&model, theta, theta_dot, &s, &Identify::default(), 2).unwrap();
    assert_eq!(b1, b2, "the basin map depends on the thread count");

    let sc = model.scale();
    // Section points settle to the sections' period_tol (1e-6) at rtol 1e-10.
    let matches = |p: &capsim::analysis::continuation::BranchPoint| {
        b1.attractors.iter().any(|a| {
            a.points.iter().any(|q| {
                (q[0] - p.theta_rad).abs() < 1e-5
                    && (q[1] - p.theta_dot_rad_s).abs() < 1e-5 * sc.omega_n()
                    && (q[2] - p.x_dot_m_s).abs() < 1e-5 * sc.l_m * sc.omega_n()
                    && (a.avg_velocity_m_s - p.avg_velocity_m_s).abs() < 1e-7
            })
        })
    };
    assert!(matches(first), "forward orbit not in the basin map: {:?}", b1.attractors);
    assert!(matches(last), "backward orbit not in the basin map: {:?}", b1.attractors);
    let dirs: Vec<&str> = b1.attractors.iter().map(|a| a.direction.as_str()).collect();
    assert!(dirs.contains(&"forward") && dirs.contains(&"backward"));
}

fn capsim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().unwrap()
}

/// Bad grids stop with exit 2 naming the flag; a good one writes the three files.
#[test]
fn basins_cli_validates_and_writes() {
    let out = std::env::temp_dir().join(format!("capsim-basins-{}", std::process::id()));
    let o = out.to_str().unwrap();
    for bad in [
        ["--grid", "theta_rad=1:0:4", "--grid", "theta_dot_rad_s=0:1:3"],
        ["--grid", "theta=0:1:4", "--grid", "theta_dot_rad_s=0:1:3"],
        ["--grid", "theta_rad=0:1:0", "--grid", "theta_dot_rad_s=0:1:3"],
        ["--grid", "theta_rad=0:1:2", "--grid", "theta_rad=0:1:3"],
        // Two doubles apart: five cells held two values.
        ["--grid", "theta_rad=1:1.0000000000000002:5", "--grid", "theta_dot_rad_s=0:1:3"],
    ] {
        let mut a = vec!["basins", "paper-fig3", "--out", o];
        a.extend(bad);
        let r = capsim(&a);
        assert_eq!(r.status.code(), Some(2), "{a:?}");
        assert!(String::from_utf8_lossy(&r.stderr).contains("--grid"), "{a:?}");
    }
    // An override of what the grid sets at every cell would be lost: refused.
    let grid = ["--grid", "theta_rad=0:1:2", "--grid", "theta_dot_rad_s=0:1:2"];
    for set in ["initial.theta_rad=5", "initial.theta_dot_rad_s=1"] {
        let mut a = vec!["basins", "paper-fig3", "--out", o, "--set", set];
        a.extend(grid);
        let r = capsim(&a);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains(&format!("--set {set}: the grid sets")), "{err}");
    }
    let r = capsim(&[
        "basins",
        "paper-fig3",
        "--grid",
        "theta_rad=-1:1:2",
        "--grid",
        "theta_dot_rad_s=-2:2:2",
        "--transient",
        "60",
        "--record",
        "4",
        "--out",
        o,
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let basins = std::fs::read_to_string(out.join("basins.csv")).unwrap();
    assert_eq!(basins.lines().count(), 5);
    let att = std::fs::read_to_string(out.join("attractors.csv")).unwrap();
    assert!(att.starts_with("attractor,period,avg_velocity_m_s,direction,"));
    assert!(std::fs::read_to_string(out.join("basins.svg")).unwrap().contains("<svg"));
    let _ = std::fs::remove_dir_all(&out);
}

/// `continue` into a directory holding `basins`' results (and the reverse)
/// is refused before the work: it replaced their shared index.html and left
/// the other's files beside its own.
#[test]
fn a_directory_of_the_other_commands_results_is_refused() {
    let out = std::env::temp_dir().join(format!("capsim-basins-mix-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let grid =
        ["--grid", "theta_rad=-1:1:3", "--grid", "theta_dot_rad_s=-1:1:3", "--transient", "5"];
    let basins = [&["basins", "paper-fig3"][..], &grid, &["--out", o]].concat();
    assert!(capsim(&basins).status.success());
    let page = std::fs::read(out.join("index.html")).unwrap();
    let cont =
        ["continue", "paper-fig3", "--param", "params.rho", "--from", "0.78", "--to", "0.79"];
    let r = capsim(&[&cont[..], &["--sweep-steps", "0", "--out", o]].concat());
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("it belongs to the results of capsim basins there (basins.csv"), "{err}");
    assert_eq!(std::fs::read(out.join("index.html")).unwrap(), page, "the page is kept");
    assert!(!out.join("branch.csv").exists());
    // Refused under the lock: the lock and the private directory went again.
    let left: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') || n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    // Its own results again are replaced as before.
    assert!(capsim(&basins).status.success());
    let _ = std::fs::remove_dir_all(&out);
}

/// `continue` or `basins` into a sweep's directory (or a validation's) is
/// refused, naming the right owner: continue replaced the sweep's page and
/// bifurcation.svg, after which `sweep --resume` refused the directory; and
/// basins blamed `capsim continue` for the sweep's bifurcation.svg.
#[test]
fn a_sweeps_or_validations_directory_is_refused_naming_its_owner() {
    let out = std::env::temp_dir().join(format!("capsim-basins-sweepmix-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let sweep = ["sweep", "paper-fig3", "--range", "0.7:0.9", "--steps", "3", "--transient", "10"];
    assert!(capsim(&[&sweep[..], &["--record", "3", "--out", o]].concat()).status.success());
    let page = std::fs::read(out.join("index.html")).unwrap();
    let cont =
        ["continue", "paper-fig3", "--param", "params.rho", "--from", "0.78", "--to", "0.79"];
    let grid = ["--grid", "theta_rad=-1:1:3", "--grid", "theta_dot_rad_s=-1:1:3"];
    for cmd in [&cont[..], &[&["basins", "paper-fig3"][..], &grid].concat()] {
        let r = capsim(&[cmd, &["--out", o]].concat());
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{err}");
        let owner = "it belongs to the results of capsim sweep there (manifest.json, sweep.csv)";
        assert!(err.contains(owner), "{err}");
    }
    assert_eq!(std::fs::read(out.join("index.html")).unwrap(), page, "the page is kept");
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("index.md"), "a suite's index\n").unwrap();
    let r = capsim(&[&cont[..], &["--out", o]].concat());
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("the results of capsim validate there (index.md)"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}
