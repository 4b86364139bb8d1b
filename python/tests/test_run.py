"""A run from Python is the CLI's run: the same trace.csv numbers bit for bit,
the same summary.json, for both engines."""

import numpy as np
import pytest

import capsim
from conftest import float_column, read_csv, read_json, same_bits

# Short enough for the test suite, long enough for many stick-slip switches.
SETS = {"run.duration_periods": 12}
SCENE = "paper-fig6-rho0.9"


def cli_sets(sets):
    return [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]


def assert_same_as_cli(run: capsim.Run, out_dir):
    header, rows = read_csv(out_dir / "trace.csv")
    assert tuple(header) == capsim.COLUMNS
    assert list(run.trace) == list(capsim.COLUMNS)
    for j, name in enumerate(header):
        if name == "mode":
            assert list(run.trace["mode"]) == [r[j] for r in rows]
        else:
            assert run.trace[name].dtype == np.float64
            assert same_bits(run.trace[name], float_column(rows, j)), name
    cli_summary = read_json(out_dir / "summary.json")
    # Everything but the command line (the CLI's argv against the script's).
    del cli_summary["provenance"]["command_line"]
    py_summary = run.summary
    del py_summary["provenance"]["command_line"]
    assert py_summary == cli_summary
    assert len(run.switches) == run.summary["n_switches"]
    # The switches chain: each starts in the mode the previous one ended in,
    # the first in the trace's first mode.
    sw = run.switches
    if sw:
        assert sw[0]["from"] == run.trace["mode"][0]
        assert all(a["to"] == b["from"] for a, b in zip(sw, sw[1:]))
        assert all(a["t_s"] <= b["t_s"] for a, b in zip(sw, sw[1:]))


@pytest.mark.parametrize("engine", ["ode", "rapier"])
def test_trace_bit_identical_to_cli(cli, tmp_path, engine):
    cli("run", SCENE, "--engine", engine, "--out", tmp_path, "--quiet", *cli_sets(SETS))
    run = capsim.run(SCENE, engine=engine, set=SETS)
    assert run.engine == engine and run.status == "ok"
    assert run.summary["n_switches"] > 10  # the comparison covers stick-slip switching
    assert_same_as_cli(run, tmp_path / engine)


def test_both_engines_one_call(cli, tmp_path):
    cli("run", SCENE, "--engine", "both", "--out", tmp_path, "--quiet", *cli_sets(SETS))
    runs = capsim.run(capsim.load(SCENE, set=SETS), engine="both")
    assert sorted(runs) == ["ode", "rapier"]
    for engine, run in runs.items():
        assert_same_as_cli(run, tmp_path / engine)


def test_liftoff_is_a_status_not_an_exception(cli, tmp_path):
    r = cli("run", "liftoff-demo", "--out", tmp_path, "--quiet", check_codes=(3,))
    assert "lift-off" in r.stderr
    run = capsim.run("liftoff-demo")
    assert run.summary["status"] == "liftoff"
    assert run.summary["liftoff_t_s"] is not None
    assert_same_as_cli(run, tmp_path / "ode")


def test_mode_codes_are_the_sliding_direction():
    run = capsim.run("sticking-mu0.1", set=SETS)  # a scene with stick phases
    assert run.mode_code.dtype == np.int8
    assert list(run.trace["mode"]) == [capsim.MODES[c + 1] for c in run.mode_code]
    # slip+ moves forward, slip- backward, stick holds: sgn(x') is the code
    # wherever the velocity is clearly nonzero.
    v = run.trace["x_dot_m_s"]
    moving = np.abs(v) > 1e-9
    assert moving.any() and (run.mode_code == 0).any()
    assert np.array_equal(np.sign(v[moving]).astype(np.int8), run.mode_code[moving])


def test_scene_parameters_si_and_dimensionless():
    s = capsim.load(SCENE, set={"params.rho": 1.5, "params.mu": 0.02})
    d, si, sc = s.params["dimensionless"], s.params["si"], s.params["scale"]
    assert d["rho"] == 1.5 and s.name == SCENE
    assert s.friction == {"static_fwd": 0.02, "static_bwd": 0.02, "kinetic_fwd": 0.02, "kinetic_bwd": 0.02}
    mgl = sc["m_kg"] * sc["g_m_s2"] * sc["l_m"]
    # k = rho m g l and M = lambda m (paper Sec. 2), to rounding.
    assert si["k_nm_per_rad"] == pytest.approx(1.5 * mgl, rel=1e-15)
    assert si["M_kg"] == pytest.approx(d["lambda"] * sc["m_kg"], rel=1e-15)
    assert s.params["normal_force"] == "rigid"
    assert "paper-fig3" in capsim.scenes() and SCENE in capsim.scenes()


def test_to_pandas_when_installed():
    pd = pytest.importorskip("pandas")
    df = capsim.run(SCENE, set=SETS).to_pandas()
    assert list(df.columns) == list(capsim.COLUMNS)
    assert isinstance(df["mode"].dtype, pd.CategoricalDtype)


def test_trace_columns_are_read_only_views_that_outlive_the_run():
    import gc

    run = capsim.run(SCENE, set=SETS)
    x, t = run.trace["x_m"], run.trace["t_s"]
    expected = x.copy()
    assert not x.flags.writeable
    with pytest.raises(ValueError):
        x[0] = 1.0
    del run
    gc.collect()
    # The samples stay alive as long as a column does.
    assert same_bits(x, expected) and len(t) == len(x)


def test_repeated_runs_of_a_scene_follow_their_overrides():
    # run() keeps the last compiled built-in scene: a run with other
    # overrides must compile them, and the first scene's runs stay the same.
    a = capsim.run("paper-fig6-rho0.9", set={"run.duration_s": 1})
    b = capsim.run("paper-fig6-rho0.9", set={"run.duration_s": 1, "params.rho": 1.5})
    c = capsim.run("paper-fig6-rho0.9", set={"run.duration_s": 1})
    assert a.summary["final_x_m"] != b.summary["final_x_m"]
    assert a.summary == c.summary
    assert (a.trace["x_m"] == c.trace["x_m"]).all()
