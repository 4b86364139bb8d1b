//! The HTML report, completions, man pages and --help examples as users call them.

use std::process::Command;

fn capsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().expect("capsim runs")
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("capsim-html-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const SUBCOMMANDS: [&[&str]; 12] = [
    &["list"],
    &["run"],
    &["bench"],
    &["validate"],
    &["sweep"],
    &["sweep", "merge"],
    &["plot"],
    &["claims"],
    &["track"],
    &["optimize"],
    &["completions"],
    &["man"],
];

#[test]
fn every_subcommand_help_shows_an_example() {
    for sub in SUBCOMMANDS {
        let mut args = sub.to_vec();
        args.push("--help");
        let o = capsim(&args);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{args:?}");
        assert!(text.contains("Examples:\n  capsim "), "{args:?} --help has no example:\n{text}");
    }
}

#[test]
fn run_html_writes_one_self_contained_page_with_both_engines() {
    let out = tmp("run");
    let o = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--engine",
        "both",
        "--html",
        "--set",
        "run.duration_periods=2",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(!page.contains("http://") && !page.contains("https://") && !page.contains(" src="));
    assert!(page.contains("\"label\":\"ode\"") && page.contains("\"label\":\"rapier\""));
    assert!(page.contains("<canvas id=\"robot\""));
}

#[test]
fn completions_and_man_pages_are_generated() {
    for shell in ["bash", "zsh", "fish"] {
        let o = capsim(&["completions", shell]);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success() && text.contains("validate"), "{shell}");
    }
    // `capsim help sweep <TAB>` offers merge, as `capsim sweep <TAB>` does
    // (clap copies help's tree before it builds the deferred subcommands).
    let fish = String::from_utf8_lossy(&capsim(&["completions", "fish"]).stdout).into_owned();
    let offers = |cond: &str| fish.lines().any(|l| l.contains(cond) && l.contains("-a \"merge\""));
    assert!(offers("__fish_capsim_using_subcommand sweep;"), "sweep <TAB>");
    assert!(
        offers("__fish_capsim_using_subcommand help; and __fish_seen_subcommand_from sweep\""),
        "help sweep <TAB>"
    );
    let o = capsim(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2), "an unknown shell is a usage error");
    let dir = tmp("man");
    let o = capsim(&["man", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = std::fs::read_to_string(dir.join("capsim-run.1")).unwrap();
    assert!(run.contains("\\-\\-html") && run.contains("Examples"));
    assert!(dir.join("capsim.1").exists() && dir.join("capsim-sweep-merge.1").exists());
}

/// A long run's page stays small: at most 20 000 frames (fewer a second of
/// robot time than 30 once the run is longer than 11 minutes) and, past
/// 40 000 mode switches, the mode bands of the kept samples. At 1e7
/// periods it held 3e8 frames and every switch (~25 GB to make).
#[test]
fn a_long_runs_page_keeps_its_frames_and_mode_bands_bounded() {
    let dir = tmp("long");
    let o = capsim(&[
        "run",
        "paper-fig6-rho0.9",
        "--set",
        "run.duration_periods=24000",
        "--set",
        "run.output_interval_s=1",
        "--html",
        "-q",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let start = page.find("id=\"capsim-data\">").unwrap() + "id=\"capsim-data\">".len();
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    let run = &data["runs"][0];
    let (frames, phases) = (run["th"].as_array().unwrap().len(), run["phases"].as_array().unwrap());
    let fps = data["fps"].as_f64().unwrap();
    let span = run["t_end"].as_f64().unwrap() - run["t0"].as_f64().unwrap();
    assert!(frames <= 20_001 && frames > 19_000, "{frames} frames");
    assert!((fps * span - 20_000.0).abs() < 1.0, "fps {fps} over {span} s");
    assert!(page.contains(&format!("at {} frames per second", &format!("{fps:.3}"))), "fps text");
    // 48 000 switches in the run: the bands are the kept samples' (one
    // sample a second: every band of this 1.1 s period is seen).
    let summary = std::fs::read_to_string(dir.join("ode/summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert!(summary["n_switches"].as_u64().unwrap() > 40_000, "{}", summary["n_switches"]);
    assert!(phases.len() > 1000 && phases.len() <= 40_001, "{} phases", phases.len());
    let modes: std::collections::HashSet<u64> =
        phases.iter().map(|p| p[2].as_u64().unwrap()).collect();
    assert!(modes.len() >= 2, "{modes:?}");
    assert!(page.len() < 8_000_000, "{} bytes", page.len());
    std::fs::remove_dir_all(&dir).unwrap();
}
