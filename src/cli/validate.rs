use std::path::PathBuf;
use std::process::ExitCode;

use std::collections::BTreeMap;

use clap::Args;

use super::CliError;
use rayon::prelude::*;

use capsim::report::files::Files;
use capsim::report::{markdown, suite, validation as out};
use capsim::trace::csv::{write_atomic, write_files};
use capsim::validate::{self, Case, CaseResult, cases, convergence, friction};

#[derive(Args)]
pub struct ValidateArgs {
    /// A suite case, a built-in scene or a scene file (report only when it is
    /// not a suite case).
    #[arg(value_parser = super::error::scene_text())]
    pub scene: Option<String>,
    /// Every case of validation/cases.toml (not with a scene).
    #[arg(long)]
    pub all: bool,
    /// With --all: leave out the cases marked `ci = false` in
    /// validation/cases.toml (none is today).
    #[arg(long, requires = "all")]
    pub ci: bool,
    /// Output directory (default: out/validation).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Scene overrides (with --all: of every case; not of the convergence study).
    #[arg(long = "set", value_name = "SECTION.KEY=VALUE")]
    pub set: Vec<String>,
    /// Run the convergence study on this scene (rapier dt 1e-2 … 1e-5, substeps 1–8).
    #[arg(long, value_name = "NAME", value_parser = super::error::scene_text())]
    pub convergence: Option<String>,
    /// Length of the convergence runs, s.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true, value_parser = super::error::number, requires = "convergence")]
    pub convergence_duration_s: f64,
    /// Also write the whole suite's report here (e.g. validation/REPORT.md).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// An upper limit on a metric of metrics.json, e.g. --max final_x_rel=2e-3
    /// (repeatable; makes an ad-hoc run or an overridden case checked).
    #[arg(long = "max", value_name = "METRIC=LIMIT")]
    pub max: Vec<String>,
    /// A lower limit on a metric, e.g. --at-least mode_agreement=0.999.
    #[arg(long = "at-least", value_name = "METRIC=LIMIT")]
    pub at_least: Vec<String>,
    /// Recompute the friction regression grid and rewrite its golden values
    /// (validation/golden/friction_grid.csv, run from the repository's top
    /// directory); prints what moved. Alone: it takes no other flag.
    #[arg(long, conflicts_with_all = ["scene", "all", "out", "set", "convergence", "report", "max", "at_least"])]
    pub update_golden: bool,
}

/// A case's error as the CLI says it: with `--all --set`, an override may
/// not fit every case, so a scene error names the case.
fn in_case(c: &Case, all: bool) -> impl Fn(capsim::study::StudyError) -> CliError + '_ {
    move |e| match e {
        e @ (capsim::study::StudyError::Scene(_) | capsim::study::StudyError::Input(_)) if all => {
            CliError::usage(format!("case `{}`: {e}", c.name))
        }
        other => other.into(),
    }
}

pub fn validate(a: ValidateArgs) -> Result<ExitCode, CliError> {
    if a.update_golden {
        // The repository's file: from anywhere else it made a stray
        // validation/golden/ in the current directory.
        let golden = std::path::Path::new(friction::GOLDEN_PATH);
        if !golden.parent().is_some_and(std::path::Path::is_dir) {
            return Err(CliError::usage(format!(
                "--update-golden rewrites {} of capsim's repository: run it from the repository's top directory (there is no {} here)",
                friction::GOLDEN_PATH,
                golden.parent().map_or(String::new(), |p| format!("{}/", p.display()))
            )));
        }
        // Against the file it replaces (the binary's copy may be older or
        // newer), read before the grid's minutes of work: one that cannot
        // be written or read is said first.
        if golden.is_dir() {
            return Err(CliError::usage(format!(
                "--update-golden: {} is a directory; move it away (it is where the golden file goes)",
                golden.display()
            )));
        }
        let on_disk = match std::fs::read_to_string(golden) {
            Ok(text) => Some(friction::parse_golden(friction::GOLDEN_PATH, &text)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => Some(Err(capsim::study::StudyError::Input(format!(
                "{}: {e}",
                friction::GOLDEN_PATH
            )))),
        };
        let rows = friction::grid()?;
        let old = match on_disk {
            Some(Ok(old)) if !old.is_empty() => old,
            Some(Ok(_)) => {
                errln!(
                    "note: the file replaced is not a golden grid (it holds no row): nothing to compare"
                );
                vec![]
            }
            Some(Err(e)) => {
                errln!("note: the file replaced is not a golden grid ({e}): nothing to compare");
                vec![]
            }
            None => {
                errln!("note: there was no {}: nothing to compare", friction::GOLDEN_PATH);
                vec![]
            }
        };
        let moved = friction::moved(&old, &rows);
        if old.is_empty() {
            outln!("friction grid: {} rows", rows.len());
        } else if moved.is_empty() {
            outln!("friction grid: nothing moved ({} rows)", rows.len());
        } else {
            outln!("| point | metric | golden | now | change |\n| --- | --- | --- | --- | --- |");
            for m in &moved {
                outln!("{m}");
            }
        }
        write_atomic(std::path::Path::new(friction::GOLDEN_PATH), &friction::to_csv(&rows))?;
        outln!("wrote {} (read `git diff` before committing it)", friction::GOLDEN_PATH);
        return Ok(ExitCode::SUCCESS);
    }
    // Checked here, not by clap: a conflict there would lift --ci's
    // requirement of --all.
    if let (true, Some(scene)) = (a.all, &a.scene) {
        return Err(CliError::usage(format!(
            "--all runs every case of validation/cases.toml: give it or a scene ({}), not both",
            capsim::error::echo(scene)
        )));
    }
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out/validation"));
    let suite = cases::suite()?;
    let selected: Vec<Case> = if a.all {
        // --set applies to every case, as to a single one: overrides of
        // [engine] keys keep each case's tolerances (is this engine
        // configuration still valid on the suite?), others make it unchecked.
        let (max, at_least) = both_limits(&a)?;
        suite
            .iter()
            .filter(|c| !a.ci || c.ci)
            .map(|c| cases::select(&c.name, &suite, &a.set, max.clone(), at_least.clone()))
            .collect()
    } else if let Some(name) = &a.scene {
        vec![single_case(name, &suite, &a)?]
    } else {
        vec![]
    };
    if selected.is_empty() && a.convergence.is_none() && a.report.is_none() {
        return Err(CliError::usage("nothing to do: give a scene, --all or --convergence NAME"));
    }
    if a.convergence.is_some() {
        let d = a.convergence_duration_s;
        use capsim::scene::load::{MAX_MAGNITUDE, MIN_MAGNITUDE};
        super::error::require(
            d.is_finite() && (MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&d),
            "--convergence-duration-s",
            super::error::num(d),
            &format!("a duration in seconds from {MIN_MAGNITUDE:e} to {MAX_MAGNITUDE:e}"),
        )?;
    }
    // Every case's overrides, and the convergence study's scene, checked
    // before the output is touched.
    for c in &selected {
        validate::load_case(c).map_err(in_case(c, a.all))?;
    }
    if let Some(name) = &a.convergence {
        let seconds = convergence::check(name, &[], a.convergence_duration_s)?;
        let what = format!("the convergence study on {name}");
        if let Some(note) = capsim::plan::study_note(seconds, &what) {
            errln!("{note}");
        }
    }
    let _made =
        a.report.as_deref().map(|p| super::output::check_file("--report", p)).transpose()?;
    let _out = super::output::prepare("--out", &out)?;
    // Where the results go, checked now (each case's directory, the index,
    // the convergence study's directory); the files inside them again as
    // they are written.
    let mut places: Vec<String> = selected.iter().map(|c| format!("{}/", c.name)).collect();
    if !selected.is_empty() {
        places.extend(["index.md".into(), "index.html".into()]);
    }
    if a.convergence.is_some() {
        places.push("convergence/".into());
    }
    if a.report.is_some() {
        places.push("friction/".into());
    }
    capsim::trace::csv::check_places(&out, places.iter().map(String::as_str))?;
    let places: Vec<&str> = places.iter().map(String::as_str).collect();
    super::output::check_no_other_results(&out, &places)?;
    if let Some(report) = a.report.as_deref() {
        // A case's own files, not its whole directory (a report beside
        // them, notes.md, collides with nothing).
        let mut taken: Vec<String> = selected
            .iter()
            .flat_map(|c| capsim::report::validation::CASE_FILES.map(|f| format!("{}/{f}", c.name)))
            .collect();
        // The index, and the directories only capsim writes into.
        let whole = ["index.md", "index.html", "convergence/", "friction/"];
        taken.extend(whole.iter().filter(|p| places.contains(p)).map(|p| p.to_string()));
        let taken: Vec<&str> = taken.iter().map(String::as_str).collect();
        super::output::check_report_outside(report, &out, &taken)?;
    }
    super::interrupt::writes_at_once();

    // Everything is computed before anything is written: an interrupt or a
    // failed case meanwhile leaves the earlier results as they were (each
    // case's files were written as it finished, and a stopped `--all`
    // left a mix of new cases and an old index.md).
    let cases: Vec<(CaseResult, Files)> = selected
        .par_iter()
        .map(|c| -> Result<(CaseResult, Files), CliError> {
            // With --all --set, an override may not fit every case: say which.
            let (r, cc) = validate::run_case(c).map_err(in_case(c, a.all))?;
            let files = out::case_files(&r, &cc)?;
            Ok((r, files))
        })
        .collect::<Result<_, _>>()?;
    let (results, case_files): (Vec<CaseResult>, Vec<Files>) = cases.into_iter().unzip();
    let study = match &a.convergence {
        Some(name) => {
            let st = convergence::study(name, &[], a.convergence_duration_s)?;
            let files = out::convergence_files(&st)?;
            Some((st, files))
        }
        None => None,
    };
    let report = match &a.report {
        Some(path) => {
            let st = study.as_ref().map(|(st, _)| st);
            let mut text = suite::suite_report(&results, st, &out, &suite, a.ci);
            let fr = friction::friction_study()?;
            let (friction_text, friction_files) = suite::friction_section(&out, &fr)?;
            text.push_str(&friction_text);
            Some((path, text, friction_files))
        }
        None => None,
    };

    // All of it written with signals held off (a few ms): an interrupt
    // leaves the earlier files or these, not a mix.
    let mut wrote = vec![];
    {
        // (`capsim::trace::csv::write_files`: `output::write_files` would
        // take the hold again.)
        let _held = super::interrupt::hold();
        for (r, files) in results.iter().zip(&case_files) {
            write_files(&out.join(&r.case), files)?;
        }
        if !results.is_empty() {
            write_atomic(&out.join("index.md"), markdown::index(&results, "").as_bytes())?;
            let index = capsim::report::html::validation::suite_index(&results);
            write_atomic(&out.join("index.html"), index.as_bytes())?;
            wrote.extend([out.join("index.md"), out.join("index.html")]);
        }
        if let Some((_, files)) = &study {
            write_files(&out.join("convergence"), files)?;
        }
        if let Some((path, text, friction_files)) = &report {
            write_files(&out, friction_files)?;
            // A device that refuses the bytes (a full disk, /dev/full) is
            // found only now: named as --report, with what was kept.
            write_atomic(path, text.as_bytes()).map_err(|e| {
                let kept = if results.is_empty() && study.is_none() {
                    String::new()
                } else {
                    format!("; the other results were written to {}", out.display())
                };
                let why = format!("--report {e}{kept}");
                if e.is_bad_input() { CliError::Usage(why) } else { CliError::Failed(why) }
            })?;
        }
        super::interrupt::mark_written();
    }

    let mut failed = 0;
    for r in &results {
        let m = &r.vs_rigid;
        outln!(
            "{:<24} {}  max|dtheta| {:.3e} rad  |dx(T)| {:.3e} m  modes {:.4}",
            r.case,
            r.status(),
            m.max_theta_rad,
            m.final_x_abs_m,
            m.mode_agreement
        );
        for f in &r.failures {
            errln!("FAIL case `{}`: {f}", r.case);
            failed += 1;
        }
    }
    for p in &wrote {
        outln!("wrote {}", super::console::path(p));
    }
    if let Some((st, _)) = &study {
        outln!(
            "convergence: order theta {:.2}, x {:.2}; wrote {}",
            st.order_theta,
            st.order_x,
            super::console::path(&out.join("convergence"))
        );
    }
    if let Some((path, _, _)) = &report {
        outln!("wrote {}", super::console::path(path));
    }
    Ok(if failed > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS })
}

/// `METRIC=LIMIT` pairs of --max / --at-least.
type Limits = BTreeMap<String, f64>;

/// `--max` and `--at-least`, each checked, and together: a metric held
/// below a bound under the one it must reach is refused before the run
/// (found only after it, as a FAIL with exit 1).
fn both_limits(a: &ValidateArgs) -> Result<(Limits, Limits), CliError> {
    let (max, at_least) = (limits("max", &a.max)?, limits("at-least", &a.at_least)?);
    for (k, hi) in &max {
        if let Some(lo) = at_least.get(k).filter(|lo| *lo > hi) {
            return Err(CliError::usage(format!(
                "--max {k}={} and --at-least {k}={}: no value is at most {} and at least {}; give a --max of at least the --at-least",
                super::error::num(*hi),
                super::error::num(*lo),
                super::error::num(*hi),
                super::error::num(*lo)
            )));
        }
    }
    Ok((max, at_least))
}

fn limits(flag: &str, args: &[String]) -> Result<Limits, CliError> {
    let mut out = BTreeMap::new();
    for a in args {
        let bad = |m: &str| CliError::usage(format!("--{flag} {a}: {m}"));
        let (k, v) =
            a.split_once('=').ok_or_else(|| bad("expected METRIC=LIMIT, e.g. final_x_rel=2e-3"))?;
        let v: f64 = v.trim().parse().map_err(|_| bad("the limit is not a number"))?;
        use capsim::scene::load::{MAX_MAGNITUDE, MIN_MAGNITUDE};
        // The bounds on every number a user gives (1e-301 and 1e13 passed).
        if !v.is_finite() || v.abs() > MAX_MAGNITUDE || (v != 0.0 && v.abs() < MIN_MAGNITUDE) {
            return Err(bad(&format!(
                "the limit must be a finite number within ±{MAX_MAGNITUDE:e} and, unless 0, at \
                 least {MIN_MAGNITUDE:e} in size"
            )));
        }
        let k = k.trim();
        if !capsim::validate::metrics::Metrics::NAMES.contains(&k) {
            let known = match strsim_nearest(k) {
                Some(n) => format!("did you mean `{n}`? (a number key of metrics.json)"),
                None => format!(
                    "the metrics are the number keys of metrics.json: {}",
                    capsim::validate::metrics::Metrics::NAMES.join(", ")
                ),
            };
            return Err(bad(&format!("`{k}` is not a metric; {known}")));
        }
        // A limit no value of the metric meets: found only after the run.
        let signed = k.starts_with("final_x_ref")
            || k == "final_x_m"
            || k.ends_with("_ref_m_s")
            || k.ends_with("_ref_j")
            || k.starts_with("min_normal");
        if flag == "max" && v < 0.0 && !signed {
            return Err(bad(&format!(
                "`{k}` is never negative, so no run meets it; give a limit >= 0"
            )));
        }
        if flag == "at-least" && k == "mode_agreement" && v > 1.0 {
            return Err(bad("`mode_agreement` is a fraction, at most 1, so no run meets it"));
        }
        // Twice, the first limit was dropped without a word.
        if out.insert(k.to_string(), v).is_some() {
            return Err(bad(&format!("`{k}` has a limit already: give each metric once")));
        }
    }
    Ok(out)
}

/// The metric nearest to `k`, if one is near.
fn strsim_nearest(k: &str) -> Option<&'static str> {
    capsim::validate::metrics::Metrics::NAMES
        .iter()
        .map(|n| (strsim::levenshtein(k, n), *n))
        .min()
        .filter(|(d, _)| *d <= 3)
        .map(|(_, n)| n)
}

/// The case for `validate NAME` (see [`cases::select`]).
fn single_case(name: &str, suite: &[Case], a: &ValidateArgs) -> Result<Case, CliError> {
    let (max, at_least) = both_limits(a)?;
    let case = cases::select(name, suite, &a.set, max, at_least);
    // An ad-hoc case is named after its file, and its results go in a
    // directory of that name inside --out.
    if matches!(case.name.as_str(), "" | "." | "..") {
        return Err(CliError::usage(format!(
            "validate {name}: the case would be named `{}` after the file, which is not a \
             directory name its results can go in; give the scene file another name",
            case.name
        )));
    }
    if case.builtin && std::path::Path::new(&case.scene).is_file() {
        errln!(
            "note: `{name}` is a suite case: its built-in scene runs, not the file {name} here (give ./{name} to validate the file)"
        );
    }
    if !case.checked {
        // A name that is no scene is said as such, before any note.
        validate::load_case(&case)?;
        let why = match suite.iter().any(|c| c.name == name) {
            true => "with these overrides has no tolerances",
            false => "is not a case of validation/cases.toml, so it has no tolerances",
        };
        errln!("note: `{name}` {why}: status `unchecked` (give --max METRIC=LIMIT to check it)");
    }
    Ok(case)
}
