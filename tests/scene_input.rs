//! Bad input gets a clear message naming the file, line and key.

use std::path::PathBuf;

use capsim::scene::load;

fn write_scene(name: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("capsim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

fn err_of(body: &str, sets: &[&str]) -> String {
    // One file per call: tests run in parallel in this process.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let p = write_scene(&format!("s{n}.toml"), body);
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match load(p.to_str().unwrap(), &sets) {
        Ok(_) => panic!("expected an error for:\n{body}\n{sets:?}"),
        Err(e) => e.to_string().replace(p.to_str().unwrap(), "FILE"),
    }
}

const OK: &str = "name = \"t\"\n[params]\nrho = 0.9\n";

#[test]
fn every_builtin_scene_loads_and_is_in_scenes_dir() {
    for (name, _) in capsim::scene::catalog::BUILTIN {
        load(name, &[]).unwrap();
        assert!(PathBuf::from(format!("scenes/{name}.toml")).is_file());
    }
    let files = std::fs::read_dir("scenes").unwrap().count();
    assert_eq!(files, capsim::scene::catalog::BUILTIN.len(), "every file in scenes/ is built in");
}

#[test]
fn unknown_key_names_file_line_column_and_key() {
    let e = err_of("name = \"t\"\n[params]\nrho = 0.9\nrhoo = 1.0\n", &[]);
    assert!(e.starts_with("FILE:4:1:"), "{e}");
    assert!(e.contains("unknown key `params.rhoo`, expected one of"), "{e}");
}

#[test]
fn wrong_type_is_located_and_says_what_the_key_takes() {
    let e = err_of("name = \"t\"\n[params]\nrho = \"stiff\"\n", &[]);
    assert_eq!(e, "FILE:3:7: `params.rho`: must be a number, not string \"stiff\"");
    // An enum given a number: its names, found from the schema.
    let e = err_of("name = \"t\"\n[model]\nnormal_force = 1\n", &[]);
    assert_eq!(e, "FILE:3:16: `model.normal_force`: must be `rigid` or `paper`");
    let e = err_of(OK, &["model.normal_force=1"]);
    assert_eq!(e, "--set model.normal_force=1: must be `rigid` or `paper`");
}

#[test]
fn a_sweep_table_is_checked_with_the_file() {
    let sweep = |steps: &str| {
        format!("{OK}[sweep]\nparam = \"params.rho\"\nfrom = 0.5\nto = 1.5\nsteps = {steps}\n")
    };
    let e = err_of(&sweep("0"), &[]);
    assert!(e.ends_with("`sweep.steps`: 0 must be a whole number from 1 to 1000000"), "{e}");
    assert!(e.starts_with("FILE:"), "the file's line, not a --steps never given: {e}");
    let e = err_of(&sweep("-1"), &[]);
    assert!(
        e.ends_with("`sweep.steps`: must be a whole number from 1 to 1000000, not integer `-1`"),
        "{e}"
    );
    // An array of tables where a table belongs.
    let e = err_of(&format!("{OK}[[sweep]]\nparam = \"params.rho\"\n"), &[]);
    assert!(e.ends_with("`sweep`: must be one table ([sweep]), not an array of tables"), "{e}");
    assert!(
        err_of(&sweep("3"), &["sweep.steps=2000000"]).starts_with("--set sweep.steps=2000000:")
    );
}

#[test]
fn negative_mass_is_rejected_with_its_line() {
    let e = err_of("name = \"t\"\n[params]\nM_kg = -0.5\nm_kg = 0.138\n", &[]);
    assert!(e.starts_with("FILE:3:1:"), "{e}");
    assert!(e.contains("`params.M_kg`") && e.contains("-0.5 must be >= 0"), "{e}");
    let e = err_of("name = \"t\"\n[params]\nM_kg = 0.5\nm_kg = 0\n", &[]);
    assert!(e.contains("`params.m_kg`") && e.contains("must be > 0"), "{e}");
}

#[test]
fn nan_and_infinity_are_rejected() {
    let e = err_of("name = \"t\"\n[params]\nrho = nan\n", &[]);
    assert!(e.contains("`params.rho`") && e.contains("NaN must be a finite number"), "{e}");
    let e = err_of("name = \"t\"\n[initial]\ntheta_rad = inf\n", &[]);
    assert!(e.contains("`initial.theta_rad`") && e.contains("finite"), "{e}");
}

#[test]
fn non_positive_time_steps_are_rejected() {
    let e = err_of("name = \"t\"\n[run]\noutput_interval_s = 0\n", &[]);
    assert!(
        e.starts_with("FILE:3:1:")
            && e.contains("`run.output_interval_s`")
            && e.contains("must be > 0"),
        "{e}"
    );
    let e = err_of("name = \"t\"\n[engine]\ndt_s = -1e-4\n", &[]);
    assert!(e.contains("`engine.dt_s`") && e.contains("must be a finite number > 0"), "{e}");
}

#[test]
fn negative_stiffness_damping_and_friction_are_rejected() {
    for (k, v) in [("rho", "-1"), ("v", "-0.1"), ("mu", "-0.01"), ("lambda", "-2")] {
        let e = err_of(&format!("name = \"t\"\n[params]\n{k} = {v}\n"), &[]);
        assert!(e.contains(&format!("`params.{k}`")) && e.contains("must be >= 0"), "{e}");
    }
    for (k, v) in
        [("k_nm_per_rad", "-1"), ("c_nms_per_rad", "-0.1"), ("l_m", "0"), ("g_m_s2", "-9.81")]
    {
        let e = err_of(&format!("name = \"t\"\n[params]\nM_kg = 0.5\n{k} = {v}\n"), &[]);
        assert!(e.contains(&format!("`params.{k}`")), "{e}");
    }
}

#[test]
fn mixing_si_and_dimensionless_is_an_error() {
    let e = err_of("name = \"t\"\n[params]\nrho = 0.9\nk_nm_per_rad = 0.3\n", &[]);
    assert!(e.contains("mixes SI keys (k_nm_per_rad) with dimensionless keys (rho)"), "{e}");
}

#[test]
fn overrides_are_validated_like_the_file() {
    let e = err_of(OK, &["params.rho=-3"]);
    assert_eq!(e, "--set params.rho=-3: -3 must be >= 0");
    let e = err_of(OK, &["params.rhoo=1"]);
    assert!(e.starts_with("--set params.rhoo=1: unknown key `params.rhoo`, expected"), "{e}");
    let e = err_of(OK, &["model.normal_force=wrong"]);
    assert_eq!(e, "--set model.normal_force=wrong: must be `rigid` or `paper`, not `wrong`");
    let e = err_of(OK, &["rho"]);
    assert!(e.contains("expected section.key=value"), "{e}");
}

/// A --set sets one key: `params={rho=1}` replaced the whole table (the
/// scene's other params silently back to their defaults), `initial={}` set
/// every initial value to 0.
#[test]
fn a_set_of_a_whole_table_is_refused() {
    for arg in ["params={rho=1}", "initial={}", "run=5", "rho=1"] {
        let e = err_of(OK, &[arg]);
        assert!(e.starts_with(&format!("--set {arg}: `")), "{e}");
        assert!(e.contains("a --set sets one key, as section.key=value"), "{e}");
    }
    let e = err_of(OK, &["params.rho={a=1}"]);
    assert!(e.contains("`params.rho` = a table: no key of a scene takes one"), "{e}");
    let m = load(write_scene("nm.toml", OK).to_str().unwrap(), &["name=other".into()]).unwrap();
    assert_eq!(m.name(), "other");
}

#[test]
fn duration_on_the_command_line_replaces_the_other_kind() {
    let p = write_scene("dur.toml", "name = \"t\"\n[run]\nduration_periods = 3\n");
    let m = load(p.to_str().unwrap(), &["run.duration_s=2.0".into()]).unwrap();
    assert!((m.scale().t_s(m.duration_tau()) - 2.0).abs() < 1e-12);
    let p = write_scene("dur2.toml", "name = \"t\"\n[run]\nduration_s = 3\n");
    let m = load(p.to_str().unwrap(), &["run.duration_periods=2".into()]).unwrap();
    assert!((m.duration_tau() - 2.0 * 2.0 * std::f64::consts::PI / m.params().omega).abs() < 1e-12);
    let e = err_of("name = \"t\"\n[run]\nduration_s = 3\nduration_periods = 2\n", &[]);
    assert!(e.contains("not both"), "{e}");
}

#[test]
fn unknown_scene_says_how_to_list() {
    let e = load("no-such-scene", &[]).unwrap_err().to_string();
    assert!(e.contains("unknown scene `no-such-scene`") && e.contains("capsim list"), "{e}");
}

#[test]
fn syntax_error_is_located() {
    let e = err_of("name = \"t\"\n[params\nrho = 1\n", &[]);
    assert!(e.starts_with("FILE:2:"), "{e}");
}

/// Numbers too large or too small for the products of the equations (1e308
/// overflowed to inf energies with exit 0; 1e-320 made quotients infinite)
/// are refused where they are set, in the file or on the command line.
#[test]
fn numbers_beyond_the_computable_range_are_refused_where_set() {
    let e = err_of("name = \"t\"\n[params]\nrho = 1e308\n", &[]);
    assert!(e.starts_with("FILE:3:1:") && e.contains("`params.rho`"), "{e}");
    assert!(e.contains("within ±1e12"), "{e}");
    let e = err_of(OK, &["params.m_kg=1e13"]);
    assert!(e.starts_with("--set params.m_kg=1e13:"), "{e}");
    let e = err_of(OK, &["ode.atol=1e-320"]);
    assert!(e.contains("--set ode.atol=1e-320: ") && e.contains("at least 1e-300"), "{e}");
    let e = err_of("name = \"t\"\n[initial]\nx_dot_m_s = -2e12\n", &[]);
    assert!(e.contains("`initial.x_dot_m_s`") && e.contains("-2e12"), "{e}");
    // The edges themselves, zero and negative values are computed with.
    for ok in ["params.rho=1e12", "initial.x_m=-1e12", "params.h=0", "ode.atol=1e-300"] {
        let p = write_scene("edges.toml", OK);
        load(p.to_str().unwrap(), &[ok.to_string()]).unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
}

/// A whole number beyond TOML's 64-bit integers is a number too large, not
/// "a string" (`--set`) or "not a number" (a file).
#[test]
fn integers_beyond_64_bits_are_called_too_large() {
    let e = err_of(OK, &["run.duration_periods=99999999999999999999999"]);
    assert!(e.contains("1e23 is beyond what capsim computes with") && !e.contains("string"), "{e}");
    let e = err_of(OK, &["params.rho=-1_000_000_000_000_000_000_000"]);
    assert!(e.contains("-1e21 is beyond"), "{e}");
    // Only numbers TOML refuses for their size: a leading zero is a string
    // still (a scene name `007`), refused where a number goes.
    let e = err_of(OK, &["params.rho=1e400"]);
    assert!(e.contains("inf must be a finite number") && !e.contains("string"), "{e}");
    let e = err_of(OK, &["params.rho=01"]);
    assert!(e.contains("must be a number, not string \"01\""), "{e}");
    let p = write_scene("zero.toml", OK);
    let m = load(p.to_str().unwrap(), &["name=007".to_string()]).unwrap();
    assert_eq!(m.name(), "007");
    let e = err_of("name = \"t\"\n[run]\nduration_periods = 99999999999999999999999\n", &[]);
    assert!(e.starts_with("FILE:3:20:") && e.contains("must be a number within ±1e12"), "{e}");
    let sweep = "name = \"t\"\n[sweep]\nparam = \"params.rho\"\nfrom = 0.5\nto = 1.0\nsteps = ";
    let e = err_of(&format!("{sweep}99999999999999999999999\n"), &[]);
    assert!(
        e.contains("`sweep.steps`: must be a whole number from 1 to 1000000, not integer"),
        "{e}"
    );
}

/// A path that is not a regular file (a FIFO, a device) is refused without
/// reading it, and a file over 1 MiB is refused by its size.
#[cfg(unix)]
#[test]
fn a_scene_path_that_is_not_a_small_regular_file_is_refused_unread() {
    for dev in ["/dev/zero", "/dev/null"] {
        let e = load(dev, &[]).unwrap_err().to_string();
        assert!(e.contains("is not a regular file"), "{e}");
    }
    let big = write_scene("big.toml", "");
    std::fs::File::options().write(true).open(&big).unwrap().set_len(3 << 30).unwrap();
    let e = load(big.to_str().unwrap(), &[]).unwrap_err().to_string();
    assert!(e.contains("a scene file is at most 1048576 bytes"), "{e}");
    std::fs::remove_file(&big).unwrap();
}

/// A number serde writes in full (1e308 as 309 digits) comes back in
/// exponent form in the message.
#[test]
fn huge_numbers_in_messages_are_written_short() {
    let e = err_of(OK, &["engine.substeps=1e308"]);
    assert!(e.contains("1e308") && e.len() < 200, "{e}");
}

/// A scene's `[sweep]` defaults are checked when it loads, as `--param`,
/// `--range` and `--steps` are (they were refused only by a sweep, as a
/// `range = (1, 1)` the user never gave).
#[test]
fn a_sweep_table_is_checked_at_load() {
    let scene = |body: &str| format!("name = \"t\"\n[params]\nrho = 0.9\n[sweep]\n{body}\n");
    for (body, words) in [
        ("param = \"bogus\"\nfrom = 0\nto = 1\nsteps = 3", "`sweep.param`: \"bogus\": give"),
        ("param = \"run.duration_s\"\nfrom = 1\nto = 2\nsteps = 3", "[run] keys change nothing"),
        ("param = \"params.rho\"\nfrom = 1\nto = 1\nsteps = 3", "`sweep.to`: equals sweep.from"),
    ] {
        let e = err_of(&scene(body), &[]);
        assert!(e.starts_with("FILE:") && e.contains(words), "{e}");
    }
    assert!(capsim::scene::load("paper-fig3", &[]).unwrap().sweep().is_some());
}

/// A long `--set` (a 60 000-entry array) is quoted by its start and its
/// length, not printed back whole; so is a long scene name.
#[test]
fn a_long_argument_is_quoted_short() {
    let array = format!("[{}]", vec!["1"; 60_000].join(","));
    let long = |set: String| load("paper-fig3", &[set]).unwrap_err().to_string();
    let e = long(format!("params.rho={array}"));
    assert!(e.starts_with("--set params.rho=[1,1,"), "{e}");
    assert!(e.contains(",1,1] (120012 characters)") && e.contains("not an array"), "{e}");
    assert!(e.len() < 200, "{} bytes", e.len());
    // A valid array with one bad entry, as [control] takes them.
    let mut t: Vec<String> = (1..=60_000).map(|i| i.to_string()).collect();
    t[7] = "-1".into();
    let e = load("table1-tracking", &[format!("control.t_s=[{}]", t.join(","))]).unwrap_err();
    let e = e.to_string();
    assert!(e.starts_with("--set control.t_s=[1,2,3,") && e.len() < 400, "{e}");
    let e = load(&"a".repeat(5000), &[]).unwrap_err().to_string();
    assert!(e.contains("a…a") && e.contains("a (5000 characters)`") && e.len() < 300, "{e}");
    // A long path keeps its file name.
    let path = format!("/nowhere/{}/misssing.toml", "d".repeat(150));
    let e = load(&path, &[]).unwrap_err().to_string();
    assert!(e.contains("/misssing.toml (173 characters): no such file"), "{e}");
}

/// Each [control] key's error names that key and its line, not t_s's.
#[test]
fn control_errors_name_their_own_key() {
    let scene = |theta0: &str, r: &str, t: &str| {
        format!(
            "name = \"t\"\n[params]\nrho = 0.9\n[control]\nt_s = [{t}]\ntheta0_rad = {theta0}\np2_over_p1 = {r}\n"
        )
    };
    let t = "0.133, 0.195, 0.275, 0.9, 1.7, 5.8, 6.6";
    for theta0 in ["0", "-1", "nan"] {
        let e = err_of(&scene(theta0, "0.3", t), &[]);
        assert!(e.starts_with("FILE:6:1:") && e.contains("`control.theta0_rad`"), "{e}");
    }
    let e = err_of(&scene("0.59", "2", t), &[]);
    assert!(
        e.starts_with("FILE:7:1:") && e.contains("`control.p2_over_p1`: 2 must be in [0, 1]"),
        "{e}"
    );
    // Phases too short for the swing: refused here, not a NaN state at τ = 0.
    let tiny = "1e-300, 2e-300, 3e-300, 4e-300, 5e-300, 6e-300, 7e-300";
    let e = err_of(&scene("0.59", "0.3", tiny), &[]);
    assert!(e.starts_with("FILE:5:1:") && e.contains("too short"), "{e}");
}

/// A [sweep] table's range is checked with the file, where it is written.
#[test]
fn a_sweep_range_that_is_not_finite_is_refused_with_its_line() {
    for (k, v) in [("to", "inf"), ("from", "nan"), ("to", "-inf")] {
        let (from, to) = if k == "from" { (v, "1.0") } else { ("0.5", v) };
        let body = format!(
            "name = \"t\"\n[params]\nrho = 0.9\n[sweep]\nparam = \"params.rho\"\nfrom = {from}\nto = {to}\nsteps = 3\n"
        );
        let e = err_of(&body, &[]);
        let line = if k == "from" { 6 } else { 7 };
        assert!(e.starts_with(&format!("FILE:{line}:1:")), "{e}");
        assert!(
            e.contains(&format!("`sweep.{k}`")) && e.contains("must be a finite number"),
            "{e}"
        );
    }
}

/// A NaN is said to be no finite number, not as if it were too small
/// ("NaN must be >= 0").
#[test]
fn a_nan_is_called_not_finite() {
    let sets = ["control.kp_per_s2=nan".to_string()];
    let e = load("table1-tracking", &sets).unwrap_err().to_string();
    assert!(e.contains("NaN is not a finite number: it must be >= 0"), "{e}");
}

/// An error is named where its value was set: `--set params.omega=0` (it
/// was blamed on the file's line of run.duration_periods) and an element
/// of a `--set` array (blamed on the file).
#[test]
fn errors_caused_by_a_set_name_that_set() {
    let e = load("paper-fig6-rho0.9", &["params.omega=-0".to_string()]).unwrap_err().to_string();
    assert!(e.starts_with("--set params.omega=-0: 0 gives the input no period"), "{e}");
    let set = "control.t_s=[1e-320,1,2,3,4,5,6]".to_string();
    let e = load("table1-tracking", &[set]).unwrap_err().to_string();
    assert!(e.starts_with("--set control.t_s=[1e-320"), "{e}");
    // A derived value out of range, from a key other than the one it is
    // blamed on: the override that set it (was the file's line of m_kg).
    let e = load("table1-si", &["params.M_kg=1e12".to_string()]).unwrap_err().to_string();
    assert!(e.starts_with("--set params.M_kg=1e12: gives lambda = M_kg/m_kg"), "{e}");
    let e = load("table1-si", &["params.l_m=1e-300".to_string()]).unwrap_err().to_string();
    assert!(e.starts_with("--set params.l_m=1e-300: "), "{e}");
    // An SI key set on a dimensionless scene: blamed on that --set (it was
    // blamed on the built-in file's [params] line).
    let set = "params.k_nm_per_rad=1".to_string();
    let e = load("paper-fig6-rho0.9", &[set]).unwrap_err().to_string();
    assert!(e.starts_with("--set params.k_nm_per_rad=1: mixes SI keys (k_nm_per_rad)"), "{e}");
}

/// A symbolic link to nothing is said to be one (it was an "unknown
/// scene"); a name outside ASCII is told what it may use.
#[cfg(unix)]
#[test]
fn a_dangling_link_and_a_non_ascii_name_are_said_as_such() {
    let dir = std::env::temp_dir().join(format!("capsim-links-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("loop.toml");
    std::os::unix::fs::symlink(&link, &link).unwrap();
    let e = load(link.to_str().unwrap(), &[]).unwrap_err().to_string();
    assert!(e.contains("is a symbolic link that leads to no file"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
    let e = err_of("name = \"капсула\"\n", &[]);
    assert!(e.contains("must start with an ASCII letter or digit"), "{e}");
}

/// A tiny number the user gave is echoed in exponent form in every rule it
/// breaks (`-1e-300 must be >= 0` was printed with 300 zeros), and a profile
/// too steep for an overridden swing names that override, not the file's
/// phase times.
#[test]
fn rejected_numbers_are_shown_short_and_blamed_where_set() {
    for (scene, set, says) in [
        ("paper-fig6-rho0.9", "params.rho=-1e-300", "-1e-300 must be >= 0"),
        ("paper-fig6-rho0.9", "params.mu=-1e-300", "-1e-300 must be >= 0"),
        ("paper-fig6-rho0.9", "params.mu_static=1e-300", "mu_static = 1e-300 is below"),
        ("paper-fig6-rho0.9", "run.duration_periods=-1e-300", "-1e-300 must be > 0"),
        ("table1-tracking", "control.p2_over_p1=-1e-300", "-1e-300 must be in [0, 1]"),
    ] {
        let e = load(scene, &[set.to_string()]).unwrap_err().to_string();
        assert!(e.starts_with(&format!("--set {set}: ")) && e.contains(says), "{set}: {e}");
        assert!(e.len() < 200, "{set}: {e}");
    }
    // A derived value below the smallest size (rho = 3.4e-304) is refused too.
    let sets: Vec<String> = ["params.k_nm_per_rad=1e-300", "params.m_kg=1e3", "params.M_kg=1e3"]
        .map(String::from)
        .to_vec();
    let e = load("table1-si", &sets).unwrap_err().to_string();
    assert!(e.contains("gives rho = k/(m g l) = 3.39") && e.contains("at least 1e-300"), "{e}");
    // A [sweep] param that is no key of a scene is refused where it is
    // written (it loaded, and sweep failed on it without the line).
    let body = format!("{OK}[sweep]\nparam = \"params.nope\"\nfrom = 0.5\nto = 1.0\nsteps = 2\n");
    let e = err_of(&body, &[]);
    assert!(e.starts_with("FILE:5:1: `sweep.param`: `params.nope` is not a key"), "{e}");
    // A literal so small it reads as 0 is refused, not run as 0; 0 itself is a value.
    let e = load("paper-fig6-rho0.9", &["params.rho=1e-400".to_string()]).unwrap_err();
    assert!(e.to_string().contains("1e-400 is too small to compute with (it reads as 0)"), "{e}");
    // In a file too, where it is written (an array's number too).
    let e = err_of("name = \"t\"\n[params]\nrho = 1e-400\n", &[]);
    assert!(e.starts_with("FILE:3:7: `params.rho`: 1e-400 is too small"), "{e}");
    let e = err_of(&format!("{OK}[control]\nt_s = [1, 2e-999]\n"), &[]);
    assert!(e.contains("`control.t_s`: 2e-999 is too small"), "{e}");
    let p = write_scene("zeros.toml", "name = \"t\"\n[params]\nrho = 0.0e5\nh = -0e-400\n");
    load(p.to_str().unwrap(), &[]).unwrap();
    for zero in ["params.rho=0.0", "params.rho=0e-5", "params.rho=-0.0"] {
        load("paper-fig6-rho0.9", &[zero.to_string()]).unwrap_or_else(|e| panic!("{zero}: {e}"));
    }
    let e = load("table1-tracking", &["control.theta0_rad=1e12".to_string()]).unwrap_err();
    let e = e.to_string();
    assert!(e.starts_with("--set control.theta0_rad=1e12: ") && e.contains("too short"), "{e}");
    // Only that error: a wrong count of t_s is the file's t_s whatever is set.
    let text = std::fs::read_to_string("scenes/table1-tracking.toml").unwrap();
    let six = text
        .replace("0.133, 0.195, 0.275, 0.9, 1.7, 5.8, 6.6", "0.133, 0.195, 0.275, 0.9, 1.7, 5.8");
    assert_ne!(six, text);
    let e = err_of(&six, &["control.theta0_rad=0.5"]);
    assert!(e.starts_with("FILE:16:") && e.contains("`control.t_s`") && e.contains("got 6"), "{e}");
    // Phases too short for the file's own swing: the file's t_s.
    let steep = text.replace(
        "0.133, 0.195, 0.275, 0.9, 1.7, 5.8, 6.6",
        "1e-14, 2e-14, 3e-14, 4e-14, 5e-14, 6e-14, 7e-14",
    );
    let e = err_of(&steep, &[]);
    assert!(
        e.starts_with("FILE:16:") && e.contains("`control.t_s`") && e.contains("too short"),
        "{e}"
    );
}
