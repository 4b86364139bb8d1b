//! Periodic-orbit continuation: the branch is the sweep's attractor where it
//! is stable, and its Floquet multipliers agree with three independent
//! computations (finite differences of the map, the pendulum's own
//! variational equation when the cart cannot move, and the linearised
//! damped pendulum at small forcing).

// Index loops over matrix rows and columns read like the formulas.
#![allow(clippy::needless_range_loop)]

use capsim::analysis::continuation::floquet::{Multiplier, multipliers};
use capsim::analysis::continuation::flow::Flow;
use capsim::analysis::continuation::{EventKind, Problem, Settings};
use capsim::analysis::poincare::SectionSettings;
use capsim::analysis::sweep::SweepSpec;
use capsim::engine::Engine;

fn problem(sets: &[&str]) -> Problem {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Problem::new("paper-fig3", &sets, "params.rho", 1).unwrap()
}

fn close(a: &[Multiplier; 3], b: &[Multiplier; 3], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| (x.re - y.re).abs() < tol && (x.im - y.im).abs() < tol)
}

/// On a stable stretch each branch point is the section point the brute-force
/// sweep settles on (both at rtol 1e-12; 1e-8 leaves room for the sweep's
/// finite transient, which contracts by |λ|max^100 < 1e-40, and the two
/// drivers' different step sequences).
#[test]
fn stable_branch_equals_the_sweeps_attractor() {
    let pr = problem(&[]);
    let branch = pr.continue_branch(1.40, 1.50, &Settings::for_range(1.40, 1.50)).unwrap();
    assert!(branch.points.len() > 10 && branch.stopped.is_none());
    let sets = vec!["ode.rtol=1e-12".to_string(), "ode.atol=1e-14".to_string()];
    let settings =
        SectionSettings { transient_periods: 100, record_periods: 4, ..Default::default() };
    let spec =
        SweepSpec::new("paper-fig3", &sets, "params.rho", vec![], Engine::Ode, settings).unwrap();
    let mut checked = 0;
    for p in branch.points.iter().step_by(7).filter(|p| p.stable) {
        let s = spec.eval(p.value);
        assert_eq!(s.period, Some(1), "rho = {}", p.value);
        let q = s.points.last().unwrap();
        let m = pr.model_at(p.value).unwrap();
        let sc = m.scale();
        let d = [
            q.theta_rad - p.theta_rad,
            (q.theta_dot_rad_s - p.theta_dot_rad_s) / sc.omega_n(),
            (q.x_dot_m_s - p.x_dot_m_s) / (sc.l_m * sc.omega_n()),
        ];
        assert!(d.iter().all(|v| v.abs() < 1e-8), "rho = {}: {d:?}", p.value);
        let dv = (s.avg_velocity_m_s - p.avg_velocity_m_s).abs();
        assert!(dv < 1e-8, "rho = {}: average velocity differs by {dv}", p.value);
        checked += 1;
    }
    assert!(checked >= 2);
}

/// The multipliers from the variational equations with saltation matrices
/// are the eigenvalues of a central finite-difference Jacobian of the
/// event-exact map (step 1e-5: truncation ~1e-10, integration noise
/// 1e-13 / 1e-5 ~ 1e-8), on an orbit without stick (ρ = 0.75) and on orbits
/// with one and two stick phases per period (ρ = 0.785, 0.79); for both
/// normal forces, and with static above kinetic friction (the field jumps at
/// break-away, so that saltation matrix is not the identity).
#[test]
fn multipliers_equal_finite_difference_jacobian_eigenvalues() {
    for nf in ["rigid", "paper", "static"] {
        let sets: Vec<String> = if nf == "static" {
            vec!["params.mu_static=0.015".into(), "params.mu_kinetic=0.01".into()]
        } else {
            vec![format!("model.normal_force={nf}")]
        };
        let sets: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
        let pr = problem(&sets);
        for rho in [0.75, 0.785, 0.79] {
            let z0 = pr.attractor(rho, 300).unwrap();
            let (z, img) = pr.newton(z0, rho).unwrap();
            let m = pr.model_at(rho).unwrap();
            let flow = Flow::new(&m, pr.rtol, pr.atol).unwrap();
            let mut fd = [[0.0; 3]; 3];
            for c in 0..3 {
                let h = 1e-5;
                let (mut zp, mut zm) = ([z[0], z[1], z[2]], [z[0], z[1], z[2]]);
                zp[c] += h;
                zm[c] -= h;
                let (a, b) = (flow.map(zp, 1, false).unwrap(), flow.map(zm, 1, false).unwrap());
                for r in 0..3 {
                    fd[r][c] = (a.z[r] - b.z[r]) / (2.0 * h);
                }
            }
            let (ours, theirs) = (multipliers(&img.jac), multipliers(&fd));
            assert!(close(&ours, &theirs, 1e-6), "{nf} rho = {rho}: {ours:?} vs {theirs:?}");
            if rho > 0.78 {
                assert!(img.stick_phases() >= 1, "{nf} rho = {rho} should stick");
                // The stick phase forgets X': one multiplier is zero.
                assert!(ours[2].abs() < 1e-9, "{nf} rho = {rho}: {ours:?}");
            }
        }
    }
}

/// θ'' = h cos ωτ + sin θ − ρθ − vθ' and its variational equation
/// [[0, 1], [cos θ − ρ, −v]], by classical RK4 (independent of DOP853).
fn pendulum_monodromy(
    z: [f64; 2],
    rho: f64,
    v: f64,
    h: f64,
    omega: f64,
) -> ([f64; 2], [[f64; 2]; 2]) {
    let f = |t: f64, y: &[f64; 6]| -> [f64; 6] {
        let (th, w) = (y[0], y[1]);
        let a = th.cos() - rho;
        // Φ' = J Φ, Φ = [[y2, y3], [y4, y5]].
        [
            w,
            h * (omega * t).cos() + th.sin() - rho * th - v * w,
            y[4],
            y[5],
            a * y[2] - v * y[4],
            a * y[3] - v * y[5],
        ]
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let n = 20_000;
    let dt = period / n as f64;
    let mut y = [z[0], z[1], 1.0, 0.0, 0.0, 1.0];
    for k in 0..n {
        let t = k as f64 * dt;
        let k1 = f(t, &y);
        let y2: [f64; 6] = std::array::from_fn(|i| y[i] + 0.5 * dt * k1[i]);
        let k2 = f(t + 0.5 * dt, &y2);
        let y3: [f64; 6] = std::array::from_fn(|i| y[i] + 0.5 * dt * k2[i]);
        let k3 = f(t + 0.5 * dt, &y3);
        let y4: [f64; 6] = std::array::from_fn(|i| y[i] + dt * k3[i]);
        let k4 = f(t + dt, &y4);
        for i in 0..6 {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    ([y[0], y[1]], [[y[2], y[3]], [y[4], y[5]]])
}

/// Eigenvalues of a 2×2 matrix, larger modulus first, as 3 multipliers with a zero.
fn eig2(m: [[f64; 2]; 2]) -> [Multiplier; 3] {
    let (tr, det) = (m[0][0] + m[1][1], m[0][0] * m[1][1] - m[0][1] * m[1][0]);
    let disc = tr * tr / 4.0 - det;
    let zero = Multiplier { re: 0.0, im: 0.0 };
    if disc < 0.0 {
        let im = (-disc).sqrt();
        [Multiplier { re: tr / 2.0, im }, Multiplier { re: tr / 2.0, im: -im }, zero]
    } else {
        let (a, b) = (tr / 2.0 + disc.sqrt(), tr / 2.0 - disc.sqrt());
        let (a, b) = if a.abs() >= b.abs() { (a, b) } else { (b, a) };
        [Multiplier { re: a, im: 0.0 }, Multiplier { re: b, im: 0.0 }, zero]
    }
}

/// With μ = 10 the cart never moves: the orbit is the pendulum's, two
/// multipliers are the pendulum's own and the third is zero (X' is not part
/// of the stick state). RK4 at T/20000 is accurate to ~1e-12.
#[test]
fn large_friction_gives_the_pendulums_multipliers() {
    let pr = problem(&["params.mu=10"]);
    let rho = 2.0;
    let z0 = pr.attractor(rho, 200).unwrap();
    let (z, img) = pr.newton(z0, rho).unwrap();
    assert!(img.switches.is_empty() && img.stick_phases() == 1, "the cart must stick throughout");
    let p = *pr.model_at(rho).unwrap().params();
    let (end, mono) = pendulum_monodromy([z[0], z[1]], rho, p.v, p.h, p.omega);
    assert!((end[0] - z[0]).abs() < 1e-8 && (end[1] - z[1]).abs() < 1e-8, "not periodic for RK4");
    let (ours, theirs) = (multipliers(&img.jac), eig2(mono));
    assert!(close(&ours, &theirs, 1e-8), "{ours:?} vs {theirs:?}");
}

/// At small forcing the cart sticks and the pendulum stays near θ = 0, so
/// the multipliers approach exp(λ T) with λ the eigenvalues of
/// A = [[0, 1], [1 − ρ, −v]]; the nonlinearity shifts them by O(θ²) ~ h².
#[test]
fn small_forcing_approaches_the_linearised_pendulum() {
    let rho = 2.0;
    let mut errs = vec![];
    for h in [1e-2, 1e-3] {
        let hs = format!("params.h={h}");
        let pr = problem(&[&hs]);
        let z0 = pr.attractor(rho, 200).unwrap();
        let (_, img) = pr.newton(z0, rho).unwrap();
        let p = *pr.model_at(rho).unwrap().params();
        let period = 2.0 * std::f64::consts::PI / p.omega;
        // λ = −v/2 ± i √(ρ − 1 − v²/4) (underdamped for ρ = 2, v = 0.8).
        let (re, im) = (-p.v / 2.0, (rho - 1.0 - p.v * p.v / 4.0).sqrt());
        let r = (re * period).exp();
        let lin = [
            Multiplier { re: r * (im * period).cos(), im: r * (im * period).sin() },
            Multiplier { re: r * (im * period).cos(), im: -r * (im * period).sin() },
            Multiplier { re: 0.0, im: 0.0 },
        ];
        let ours = multipliers(&img.jac);
        let mut lin_sorted = lin;
        if lin_sorted[0].im < 0.0 {
            lin_sorted.swap(0, 1);
        }
        let err = ours
            .iter()
            .zip(&lin_sorted)
            .map(|(a, b)| (a.re - b.re).abs().max((a.im - b.im).abs()))
            .fold(0.0, f64::max);
        errs.push(err);
    }
    assert!(errs[1] < 1e-6, "h = 1e-3: {errs:?}");
    assert!(errs[1] < errs[0] / 20.0, "not converging like h^2: {errs:?}");
}

/// The paper's "bifurcation at 0.7915" (Fig. 3): near ρ = 0.78 the
/// period-1 orbit stays stable and only its switching structure changes
/// (a stick phase appears at 0.78385 rigid / 0.78351 paper, to within the
/// 1e-4 of `capsim sweep --locate` in validation/PAPER_CLAIMS.md).
#[test]
fn paper_claim_near_0_78_is_a_grazing_sliding_point() {
    let c = capsim::analysis::continuation::claim_study(0.77, 0.80).unwrap();
    for (v, onset) in c.variants.iter().zip([0.7839, 0.7835]) {
        assert!(v.branch.points.iter().all(|p| p.stable), "{}", v.variant);
        let e = v.branch.events.iter().find(|e| e.stick_phases == (0, 1)).unwrap();
        assert!((e.value - onset).abs() < 1e-4, "{}: {}", v.variant, e.value);
        assert!(e.bracket < 1e-8, "{}: located to {}", v.variant, e.bracket);
        assert!(v.branch.events.iter().all(|e| e.kind.as_str() == "grazing"));
    }
    let md = capsim::report::continuation::claim_markdown(&c);
    println!("{md}");
    assert!(md.contains("no fold, period doubling or torus"));
}

/// The model is mirror-symmetric (θ → −θ, X → −X, τ → τ + T/2), so the
/// fold where the forward and backward orbits meet is the pitchfork of the
/// symmetric (zero-drift) orbit: continuing that orbit from ρ = 1.5 down
/// finds a multiplier through +1 at the same ρ (1e-8: both located to 1e-9,
/// each on its own branch; the symmetric orbit drifts by < 1e-8 m/s against
/// ~1e-2 m/s of the moving ones, integration error at rtol 1e-12, away from
/// the located point itself, where Newton is near-singular).
#[test]
fn the_fold_of_the_moving_orbits_is_the_pitchfork_of_the_symmetric_orbit() {
    let pr = problem(&[]);
    let sym = pr.continue_branch(1.5, 0.95, &Settings::for_range(1.5, 0.95)).unwrap();
    assert!(
        sym.points.iter().filter(|p| p.event.is_none()).all(|p| p.avg_velocity_m_s.abs() < 1e-8),
        "not the symmetric orbit"
    );
    let bp: Vec<_> = sym.events.iter().filter(|e| e.kind.as_str() == "branch-point").collect();
    assert_eq!(bp.len(), 1, "{:?}", sym.events);
    let moving = pr.continue_branch(0.98, 1.02, &Settings::for_range(0.98, 1.02)).unwrap();
    let fold = moving.events.iter().find(|e| e.kind.as_str() == "fold").unwrap();
    assert!((fold.value - bp[0].value).abs() < 1e-8, "{} vs {}", fold.value, bp[0].value);
    assert!((fold.value - PITCHFORK_RIGID).abs() < 1e-10, "{}", fold.value);
}

/// The pitchfork of `paper-fig3` (rigid) from an independent solver
/// (`scripts/bifurcation-check`: RK4 at 16 000 steps a period, the root of
/// det(G' + I) of the symmetric orbit's half-period map, good to ~1e-11).
const PITCHFORK_RIGID: f64 = 1.005477561097;

/// Continued over the paper's whole range in large steps (0.126 in
/// arclength there), the moving branch turns at the pitchfork onto its
/// mirror twin: the fold is reported and located as finely as in small
/// steps. It was missed: the three best golden-section points, 1e-4 apart
/// next to the singular point, had p only to 1e-9 and showed no turn.
#[test]
fn the_pitchfork_is_located_from_large_steps_too() {
    let pr = problem(&[]);
    let b = pr.continue_branch(0.05, 5.1, &Settings::for_range(0.05, 5.1)).unwrap();
    assert_one_fold_at_the_pitchfork(&b);
}

/// The branch's one fold, at the pitchfork to 1e-10.
fn assert_one_fold_at_the_pitchfork(b: &capsim::analysis::continuation::Branch) {
    let folds: Vec<_> = b.events.iter().filter(|e| e.kind.as_str() == "fold").collect();
    assert_eq!(folds.len(), 1, "{:?}", b.events);
    assert!((folds[0].value - PITCHFORK_RIGID).abs() < 1e-10, "{}", folds[0].value);
}

/// A range far wider than the branch (`--to 1e12`) still follows it: the
/// smallest step is 1e-7 of the start's size, not of the range (1e5: the
/// branch stopped at its first point).
#[test]
fn a_range_far_wider_than_the_branch_still_follows_it() {
    let pr = problem(&[]);
    let b = pr.continue_branch(0.77, 1e12, &Settings::for_range(0.77, 1e12)).unwrap();
    assert_one_fold_at_the_pitchfork(&b);
    // A range within the start's size keeps its own smallest step.
    assert_eq!(Settings::for_range(0.77, 0.8).ds_min, (0.8f64 - 0.77).abs() * 1e-7);
}

/// With μs > μk on `sticking-mu0.1` the stable branch ends near ρ = 0.9697033,
/// where the holding friction inside its stick phase reaches the static
/// limit (backwards): past it the stick phase breaks and no period-1 orbit
/// continues. The continuation stops there and says which guard grazes; the
/// tangent's p-component, spoiled by the p-difference straddling that point,
/// is not reported as a fold (there is no multiplier near +1: 0.924 at most).
#[test]
fn a_branch_ending_at_a_grazing_stops_there_without_a_false_fold() {
    let sets: Vec<String> =
        ["params.mu_static=0.15", "params.mu_kinetic=0.1"].iter().map(|s| s.to_string()).collect();
    let pr = Problem::new("sticking-mu0.1", &sets, "params.rho", 1).unwrap();
    let b = pr.continue_branch(0.96, 0.98, &Settings::for_range(0.96, 0.98)).unwrap();
    assert!(b.events.is_empty(), "{:?}", b.events);
    let last = b.points.last().unwrap().value;
    assert!((last - 0.9697033).abs() < 1e-6, "ends at {last}");
    let why = b.stopped.expect("stopped early");
    assert!(why.contains("static limit, backwards"), "{why}");
    let within: f64 =
        why.rsplit("within ").next().unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(within < 1e-6, "{why}");
}

/// `--period 2` continues fixed points of P²: on a period-1 orbit its
/// multipliers are the squares of the period-1 ones (1e-8: two independent
/// integrations at rtol 1e-12).
#[test]
fn period_two_multipliers_are_squares_on_a_period_one_orbit() {
    let one = problem(&[]);
    let two = Problem::new("paper-fig3", &[], "params.rho", 2).unwrap();
    let z0 = one.attractor(1.4, 200).unwrap();
    let (z1, img1) = one.newton(z0, 1.4).unwrap();
    let (z2, img2) = two.newton(z0, 1.4).unwrap();
    assert!((0..3).all(|i| (z1[i] - z2[i]).abs() < 1e-9));
    let (m1, m2) = (multipliers(&img1.jac), multipliers(&img2.jac));
    let sq: Vec<(f64, f64)> =
        m1.iter().map(|m| (m.re * m.re - m.im * m.im, 2.0 * m.re * m.im)).collect();
    for a in &m2 {
        // λ² of a conjugate pair keeps the order by modulus; compare as a set.
        assert!(
            sq.iter().any(|s| (a.re - s.0).abs() < 1e-8 && (a.im - s.1).abs() < 1e-8),
            "{m2:?} vs {sq:?}"
        );
    }
}

/// A smooth period doubling of the model (pure slip, no stick phase): at
/// ρ = 0.508, going down in v, the period-1 orbit's multiplier passes −1 at
/// v* ≈ 0.40318 and the sweep's attractor below v* has period 2. Located to
/// 1e-8 from both sides: on the period-1 branch as `period-doubling` (a
/// multiplier −1), on the period-2 branch, continued from the sweep's
/// period-2 attractor at v = 0.37, as the point it grows from (a multiplier
/// +1, the other two the squares of the period-1 ones).
#[test]
fn period_doubling_is_located_from_both_branches() {
    let rho = "params.rho=0.5081632653061224";
    let one = Problem::new("paper-fig3", &[rho.to_string()], "params.v", 1).unwrap();
    let b1 = one.continue_branch(0.45, 0.36, &Settings::for_range(0.45, 0.36)).unwrap();
    let pd: Vec<_> = b1.events.iter().filter(|e| e.kind == EventKind::PeriodDoubling).collect();
    assert_eq!(pd.len(), 1, "{:?}", b1.events);
    let pd1 = pd[0];
    assert!(pd1.bracket < 1e-8 && pd1.stick_phases == (0, 0), "{pd1:?}");
    assert!((pd1.after[0].re + 1.0).abs() < 1e-6 && pd1.after[0].im == 0.0, "{pd1:?}");
    // Stable above v*, unstable below: the period-2 attractor takes over.
    let (above, below) = (&b1.points[0], b1.points.last().unwrap());
    assert!(above.stable && !below.stable);

    // 600 periods: the multiplier −0.91 at v = 0.45 contracts to 1e-24.
    let settings =
        SectionSettings { transient_periods: 600, record_periods: 8, ..Default::default() };
    let spec =
        SweepSpec::new("paper-fig3", &[rho.to_string()], "params.v", vec![], Engine::Ode, settings)
            .unwrap();
    assert_eq!(spec.eval(0.37).period, Some(2));
    assert_eq!(spec.eval(0.45).period, Some(1));

    let two = Problem::new("paper-fig3", &[rho.to_string()], "params.v", 2).unwrap();
    let b2 = two.continue_branch(0.37, 0.41, &Settings::for_range(0.37, 0.41)).unwrap();
    assert!(b2.points[0].stable);
    let pd2: Vec<_> = b2.events.iter().filter(|e| e.kind == EventKind::PeriodDoubling).collect();
    assert_eq!(pd2.len(), 1, "{:?}", b2.events);
    let pd2 = pd2[0];
    assert_eq!(pd2.doubled_from, Some(1));
    assert!((pd2.value - pd1.value).abs() < 1e-8, "{} vs {}", pd2.value, pd1.value);
    // The independent solver's v* (scripts/bifurcation-check: det(P' + I) = 0):
    // the turning point of the doubled branch is fitted as finely as a fold.
    assert!((pd2.value - 0.403180548663).abs() < 1e-10, "{}", pd2.value);
    // P² at the period-1 orbit: the squares of its multipliers.
    let sq = pd1.after.map(|m| m.re * m.re - m.im * m.im);
    for m in &pd2.after {
        assert!(sq.iter().any(|s| (m.re - s).abs() < 1e-6), "{:?} vs {sq:?}", pd2.after);
    }
}

fn capsim(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_capsim")).args(args).output().unwrap()
}

/// Bad flag values stop before any work with exit 2 and name the flag.
#[test]
fn continue_rejects_bad_flags_with_exit_2() {
    let out = std::env::temp_dir().join(format!("capsim-cont-bad-{}", std::process::id()));
    let o = out.to_str().unwrap();
    for (args, flag) in [
        (vec!["--from", "1", "--to", "1"], "--to"),
        (vec!["--from", "1", "--to", "2", "--period", "0"], "--period"),
        (vec!["--from", "nan", "--to", "2"], "--from"),
        (vec!["--from", "1", "--to", "2", "--param", "params.rhoo"], "--param"),
        // An override of the continued key would be lost; a key that changes
        // nothing gave a flat branch; an end whose one orbit is 1e12 periods
        // of τ long was found only when the branch got there.
        (vec!["--from", "1", "--to", "2", "--set", "params.rho=2"], "--set params.rho=2: --param"),
        (
            vec![
                "--param",
                "params.mu",
                "--from",
                "0.01",
                "--to",
                "0.02",
                "--set",
                "params.mu_forward=0.01",
                "--set",
                "params.mu_backward=0.02",
            ],
            "params.mu changes nothing in this scene",
        ),
        (
            vec!["--param", "params.omega", "--from", "1.7", "--to", "1e-12", "--transient", "5"],
            "at the parameter value 1e-12",
        ),
    ] {
        let mut a = vec!["continue", "paper-fig3", "--out", o];
        if !args.contains(&"--param") {
            a.extend(["--param", "params.rho"]);
        }
        a.extend(args.iter());
        let r = capsim(&a);
        assert_eq!(r.status.code(), Some(2), "{a:?}");
        assert!(
            String::from_utf8_lossy(&r.stderr).contains(flag),
            "{a:?}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
    }
    assert!(!out.exists(), "nothing is written on bad input");
}

/// The three output files, with the contract's columns.
#[test]
fn continue_writes_branch_events_and_svg() {
    let out = std::env::temp_dir().join(format!("capsim-cont-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let r = capsim(&[
        "continue",
        "paper-fig3",
        "--param",
        "params.rho",
        "--from",
        "0.78",
        "--to",
        "0.79",
        "--sweep-steps",
        "3",
        "--out",
        o,
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let branch = std::fs::read_to_string(out.join("branch.csv")).unwrap();
    assert_eq!(
        branch.lines().next().unwrap(),
        "value,period,stable,max_abs_multiplier,mult1_re,mult1_im,mult2_re,mult2_im,mult3_re,mult3_im,theta_rad,theta_dot_rad_s,x_dot_m_s,avg_velocity_m_s,stick_phases_per_period,event"
    );
    let events = std::fs::read_to_string(out.join("events.csv")).unwrap();
    assert_eq!(events.lines().next().unwrap(), "value,kind,detail");
    assert!(events.lines().skip(1).any(|l| l.contains(",grazing,")));
    assert!(std::fs::read_to_string(out.join("bifurcation.svg")).unwrap().contains("<svg"));
    assert!(!String::from_utf8_lossy(&r.stderr).contains("turned back"));
    let _ = std::fs::remove_dir_all(&out);
}

/// A parameter of tiny size is written as the trace writes numbers,
/// `1e-300`, as every CSV capsim writes has it (it was 301 digits of
/// `0.000…1`).
#[test]
fn a_tiny_parameter_is_written_with_its_exponent() {
    let out = std::env::temp_dir().join(format!("capsim-cont-tiny-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let args = ["continue", "paper-fig3", "--param", "params.rho", "--from", "1e-300"];
    let r = capsim(&[&args[..], &["--to", "2e-300", "--out", o]].concat());
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let branch = std::fs::read_to_string(out.join("branch.csv")).unwrap();
    let row = branch.lines().nth(1).unwrap();
    assert!(row.starts_with("1e-300,1,true,"), "{row}");
    assert!(row.len() < 300, "{row}");
    let _ = std::fs::remove_dir_all(&out);
}

/// A branch that turns at a fold and leaves the range at the `--from` end
/// says so, naming the fold (it ended silently short of `--to`).
#[test]
fn a_branch_that_turns_back_says_where_it_ends() {
    let out = std::env::temp_dir().join(format!("capsim-cont-back-{}", std::process::id()));
    let o = out.to_str().unwrap();
    let args = ["continue", "paper-fig3", "--param", "params.rho", "--from", "0.98"];
    let r = capsim(&[&args[..], &["--to", "1.1", "--sweep-steps", "0", "--out", o]].concat());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(
        err.contains("the branch turned back at the fold at params.rho = 1.005477561 and ends at params.rho = 0.98 on the --from side"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The estimate a continuation prints first is within its stated factor
/// of the time measured for `paper-fig3` over ρ (0.46 s here), and grows
/// with the period: a branch down to ω = 1e-4 is estimated at fifty times
/// one that keeps its first point's period.
#[test]
fn a_continuations_estimate_follows_the_period_over_the_range() {
    let rho = Problem::new("paper-fig3", &[], "params.rho", 1).unwrap();
    let s = rho.estimate_seconds(0.5, 1.0, 300);
    assert!((0.05..2.0).contains(&s), "{s}");
    let omega = Problem::new("paper-fig3", &[], "params.omega", 1).unwrap();
    let slow = omega.estimate_seconds(1.7, 1e-4, 0);
    let near = omega.estimate_seconds(1.7, 1.69, 0);
    assert!(slow > 50.0 * near && slow > 20.0, "{slow} against {near}");
    let doubled = Problem::new("paper-fig3", &[], "params.omega", 2).unwrap();
    assert!(doubled.estimate_seconds(1.7, 1e-4, 0) > 1.9 * slow);
    // And with the stiffness: a branch to v = 1e6 keeps its period but
    // steps at 1e-5 τ out there (it was priced as at v = 1.4, ~1 s).
    let v = Problem::new("paper-fig3", &[], "params.v", 1).unwrap();
    let stiff = v.estimate_seconds(1.4, 1e6, 300);
    assert!(stiff > 600.0 && stiff > 1000.0 * v.estimate_seconds(1.4, 1.5, 300), "{stiff}");
}

/// One stiff run is priced at its stable step: 10 periods of `paper-fig3`
/// at v = 1e6 take 8.3 s here (5.78e6 steps: `capsim run paper-fig3 --set
/// params.v=1e6 --set run.duration_periods=10`), at v = 0.8 a millisecond.
#[test]
fn a_stiff_runs_estimate_counts_its_stable_steps() {
    let m = |v: &str| {
        let sets = [format!("params.v={v}"), "run.duration_periods=10".to_string()];
        capsim::scene::load("paper-fig3", &sets).unwrap()
    };
    let ode = capsim::engine::Engine::Ode;
    let stiff = capsim::plan::study_seconds(&m("1e6"), ode, 1, 1);
    assert!((8.3 / 2.0..8.3 * 2.0).contains(&stiff), "{stiff}");
    assert!(capsim::plan::study_seconds(&m("0.8"), ode, 1, 1) < 0.01);
    // A tracked run's fast mode (a large gain) is excited throughout: its
    // steps follow the oscillation. At kp = 1e11 the run takes 54 s (35.5e6
    // steps); counted at the stability reach it was estimated at 1.3 s.
    let tracked = |kp: &str| {
        let sets = [format!("control.kp_per_s2={kp}")];
        let m = capsim::scene::load("table1-tracking", &sets).unwrap();
        capsim::plan::study_seconds(&m, ode, 1, 1)
    };
    let fast = tracked("1e11");
    assert!((54.0 / 2.0..54.0 * 2.0).contains(&fast), "{fast}");
    assert!(tracked("400") < 0.05, "{}", tracked("400"));
    // `capsim track` says so before its runs (it ran minutes without a word).
    let load =
        |s: &str, kp: &str| capsim::scene::load(s, &[format!("control.kp_per_s2={kp}")]).unwrap();
    let engines = [ode, capsim::engine::Engine::Rapier];
    let models = [load("table1-tracking", "1e11"), load("pdc-tracking", "1e11")];
    let note = capsim::plan::runs_note(&models, &engines).expect("a note");
    assert!(note.starts_with("note: about 1 min of solving (4 runs, the longest"), "{note}");
    let calm = [load("table1-tracking", "400"), load("pdc-tracking", "400")];
    assert_eq!(capsim::plan::runs_note(&calm, &engines), None);
}
