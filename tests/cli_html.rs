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
