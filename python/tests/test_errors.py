"""Every error class the CLI reports is raised from Python as its exception,
with the CLI's message (its stderr line minus `error: `) and, where the
library knows them, the file, line, column, key and --set argument."""

import os
import re

import pytest

import capsim
from conftest import cli_message

SCENE = "paper-fig6-rho0.9"


def cli_error(cli, args, code):
    return cli_message(cli(*args, check_codes=(code,)).stderr)


def scene_file(tmp_path, params_extra):
    """paper-fig6-rho0.9's text with lines added to [params]."""
    text = (capsim_root() / "scenes" / f"{SCENE}.toml").read_text()
    text = text.replace("[params]\n", "[params]\n" + params_extra + "\n", 1)
    p = tmp_path / "bad.toml"
    p.write_text(text)
    return p


def capsim_root():
    from conftest import REPO

    return REPO


def test_unknown_scene(cli):
    msg = cli_error(cli, ["run", "no-such-scene"], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.load("no-such-scene")
    assert str(e.value) == msg
    assert e.value.file is None and e.value.key is None


def test_missing_file(cli):
    msg = cli_error(cli, ["run", "nowhere/scene.toml"], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.run("nowhere/scene.toml")
    assert str(e.value) == msg
    assert e.value.file == "nowhere/scene.toml"


def test_syntax_error_is_located(cli, tmp_path):
    p = scene_file(tmp_path, "not_a_key = 1.0")
    msg = cli_error(cli, ["run", p], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.load(str(p))
    assert str(e.value) == msg
    # "file:line:column: message", and the attributes say the same.
    assert msg.startswith(f"{p}:{e.value.line}:{e.value.column}: ")
    assert e.value.file == str(p) and e.value.line == 5


def test_invalid_value_in_file_names_key_and_line(cli, tmp_path):
    p = scene_file(tmp_path, "")
    p.write_text(p.read_text().replace("rho = 0.9", "rho = -0.9"))
    msg = cli_error(cli, ["run", p], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.load(str(p))
    assert str(e.value) == msg
    assert (e.value.key, e.value.file, e.value.line) == ("params.rho", str(p), 7)


@pytest.mark.parametrize(
    "arg, key",
    [
        ("params.rho=-1", "params.rho"),  # out of range: Invalid, from --set
        ("params.rho=fast", "params.rho"),  # wrong type: Override
        ("params.nope=1", "params.nope"),  # unknown key: Override
        ("params.rho", None),  # no value: Override
    ],
)
def test_bad_set(cli, arg, key):
    msg = cli_error(cli, ["run", SCENE, "--set", arg], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.run(SCENE, set=[arg])
    assert str(e.value) == msg
    assert e.value.arg == arg and e.value.key == key


def test_set_dict_is_the_cli_flag(cli):
    msg = cli_error(cli, ["run", SCENE, "--set", "params.v=-0.5"], 2)
    with pytest.raises(capsim.SceneError, match=re.escape(msg)):
        capsim.load(SCENE, set={"params.v": -0.5})


def test_step_size_underflow_is_a_simulation_error(cli, tmp_path):
    # A step below what f64 resolves at t = 0, over a run short enough
    # that the step count is within the limit checked before work.
    sets = ["ode.max_step=1e-16", "run.duration_s=1e-8"]
    msg = cli_error(cli, ["run", SCENE, "--out", tmp_path, *sum((["--set", s] for s in sets), [])], 1)
    # Its 5.7e8 forced steps are noted first, as the CLI notes them.
    with pytest.warns(capsim.CostWarning, match="ode.max_step = 1e-16"):
        with pytest.raises(capsim.SimulationError) as e:
            capsim.run(SCENE, set=sets)
    assert str(e.value) == msg
    assert (e.value.engine, e.value.scene, e.value.tau) == ("ode", SCENE, 0.0)


def test_painleve_is_a_simulation_error(cli, tmp_path):
    sets = ["params.lambda=0.01", "params.mu=2"]
    msg = cli_error(cli, ["run", SCENE, "--out", tmp_path, *sum((["--set", s] for s in sets), [])], 1)
    assert "Painlev" in msg
    with pytest.raises(capsim.SimulationError) as e:
        capsim.run(SCENE, set=sets)
    assert str(e.value) == msg and e.value.tau == 0.0  # the light cart cannot start slipping


def test_sweep_and_validate_raise_scene_errors(cli, tmp_path):
    msg = cli_error(cli, ["sweep", SCENE, "--param", "params.rho", "--range", "0:1", "--steps", "2",
                          "--set", "params.v=-1", "--out", tmp_path], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.sweep(SCENE, param="params.rho", range=(0, 1), steps=2, set={"params.v": -1})
    assert str(e.value) == msg
    msg = cli_error(cli, ["validate", "no-such-scene", "--out", tmp_path], 2)
    with pytest.raises(capsim.SceneError) as e:
        capsim.validate("no-such-scene")
    assert str(e.value) == msg


def test_hierarchy():
    assert issubclass(capsim.SceneError, capsim.CapsimError)
    assert issubclass(capsim.SimulationError, capsim.CapsimError)
    assert not issubclass(capsim.SceneError, capsim.SimulationError)
    with pytest.raises(ValueError, match="engine `euler`"):
        capsim.run(SCENE, engine="euler")
    assert issubclass(capsim.InputError, capsim.CapsimError)
    assert issubclass(capsim.InputError, ValueError)


def test_costly_runs_are_refused_before_work_with_the_cli_message(cli, tmp_path):
    # Each of these would exhaust memory or run for hours: refused at once.
    for sets, engine in [
        ({"engine.dt_s": 1e-9}, "rapier"),
        ({"engine.substeps": 1000, "engine.solver_iterations": 1000}, "rapier"),
        ({"ode.max_step": 1e-12}, "ode"),
        ({"params.omega": 1e-9, "run.output_interval_s": 1e9}, "ode"),
    ]:
        args = ["run", SCENE, "--engine", engine, "--out", tmp_path]
        for k, v in sets.items():
            args += ["--set", f"{k}={v!r}"]
        msg = cli_error(cli, args, 2)
        with pytest.raises(capsim.InputError) as e:
            capsim.run(SCENE, engine=engine, set=sets)
        assert str(e.value) == msg
    # A trace kept in memory has its own, lower limit than trace.csv's.
    with pytest.raises(capsim.InputError, match="kept in memory"):
        capsim.run(SCENE, set={"run.output_interval_s": 1e-6})


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(steps=10**9), "steps = 1000000000: must be a whole number from 1 to 1000000"),
        (dict(steps=-1), "steps = -1"),
        (dict(steps=3.0), "steps = 3.0"),
        (dict(steps=True), "steps = True"),
        (dict(record=0), "record = 0"),
        (dict(record=10**12), "record = 1000000000000"),
        (dict(transient=10**7), "transient = 10000000"),
        (dict(period_tol=float("nan")), "period_tol = nan"),
        (dict(period_tol=0), "period_tol = 0"),
        (dict(threads=10**6), "threads = 1000000"),
        (dict(range=(0.5, 1, 2)), "range = (0.5, 1, 2)"),
        (dict(range=(-1e308, 1e308)), "within ±1e12"),
        (dict(shard=(2**62, 2**62 + 1)), "need 0 <= I < N <= 4"),
        (dict(shard=(1, 100)), "need 0 <= I < N <= 4"),
        (dict(engine="both"), 'engine `both`: must be "ode" or "rapier"'),
        (dict(param=""), 'param = "": give the swept key as SECTION.KEY'),
        (dict(param="params."), 'param = "params.": give the swept key as SECTION.KEY'),
        (dict(set={"params.rho": 2}), "the sweep sets params.rho at every point"),
    ],
)
def test_sweep_arguments_are_checked_before_work(kwargs, needle):
    args = dict(param="params.rho", range=(0.5, 1.0), steps=4, transient=2, record=2)
    args.update(kwargs)
    with pytest.raises(capsim.InputError) as e:
        capsim.sweep("paper-fig3", **args)
    assert needle in str(e.value)


def test_a_sweep_point_too_long_to_integrate_is_an_error_row():
    # One such point is an error row; a sweep whose first and last points
    # both are is refused before any work.
    sw = capsim.sweep("paper-fig3", param="params.omega", range=(1.7, 1e-12), steps=2,
                      transient=2, record=2)
    assert sw.table["outcome"] == ["ok", "error"]
    assert "of integration" in sw.table["message"][1]
    with pytest.raises(capsim.InputError, match="a point of the sweep"):
        capsim.sweep("paper-fig3", param="params.omega", range=(1e-12, 1e-12), steps=1,
                     transient=2, record=2)


@pytest.mark.parametrize(
    "args, kwargs, needle",
    [
        (("table1-tracking", "params.rho", 0.78, 0.79), {}, "needs a harmonic input"),
        (("paper-fig3", "params.rho", 0.78, 1e300), {}, "to = 1e+300"),
        (("paper-fig3", "params.rho", 0.78, 0.79), dict(period=2.5), "period = 2.5"),
        (("paper-fig3", "params.rho", 0.78, 0.79), dict(period=True), "period = True"),
        (("paper-fig3", "params.rho", 0.78, 0.79), dict(transient=10**12), "transient = "),
        (("paper-fig3", "params.rho", -5, -1), {}, "-5 must be >= 0"),
        (("paper-fig3", "params.omega", 1e-9, 1e-8), {}, "of integration"),
    ],
)
def test_continue_arguments_are_checked_before_work(args, kwargs, needle):
    with pytest.raises(capsim.InputError) as e:
        capsim.continue_(*args, **kwargs)
    assert needle in str(e.value)


def test_a_numpy_bool_is_not_a_number():
    import numpy as np

    # np.True_ converts to 1.0 through __float__: it ran sweeps from 1.0 and
    # continued branches to 0.0, where Python's own True is refused.
    with pytest.raises(capsim.InputError, match="range = "):
        capsim.sweep("paper-fig3", param="params.rho", range=(np.True_, 1.0), steps=2,
                     transient=2, record=2)
    with pytest.raises(capsim.InputError, match="period_tol = "):
        capsim.sweep("paper-fig3", param="params.rho", range=(0.5, 1.0), steps=2,
                     transient=2, record=2, period_tol=np.True_)
    with pytest.raises(capsim.InputError, match="to = "):
        capsim.continue_("paper-fig3", "params.rho", 0.78, np.False_, transient=5)


def test_a_continuation_next_to_the_identity_map_ends():
    # At omega = 1e11 the period is 6e-11 and the map within 1e-11 of the
    # identity, where the eigenvalue iteration never converged: the call
    # (and Ctrl-C with it) hung.
    # In a child process, so that a regression fails at the timeout instead
    # of hanging the suite.
    import subprocess
    import sys

    script = ("import capsim; r = capsim.continue_('paper-fig3', 'params.omega', 1e11, 1e12, "
              "transient=0); print(len(r['branch']['value']))")
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert int(r.stdout) > 0


def test_set_must_be_a_mapping_or_strings_on_one_line():
    with pytest.raises(capsim.InputError, match="set = 5"):
        capsim.run(SCENE, set=5)
    with pytest.raises(capsim.SceneError, match="must be one line") as e:
        capsim.load(SCENE, set=["params.rho=1\nparams.v=2"])
    assert "\n" not in str(e.value)


def test_a_scene_path_may_be_a_pathlib_path_and_file_is_only_ever_a_file(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text((capsim_root() / "scenes" / f"{SCENE}.toml").read_text())
    assert capsim.load(p).name == SCENE
    # A sweep point's own value is named in the message, not as a file.
    sw = None
    with pytest.raises(capsim.SceneError) as e:
        sw = capsim.sweep(SCENE, param="params.rho", range=(-2, -1), steps=2, transient=1, record=1)
    assert sw is None and e.value.file is None and "a point of the sweep" in str(e.value)


def test_a_path_or_value_that_is_not_utf8_is_an_input_error(tmp_path):
    # os.fsdecode of a non-UTF-8 file name: lone surrogates, which reached
    # the extension and came back as a bare UnicodeEncodeError.
    import os
    import pathlib

    name = os.fsdecode(b"\xff.toml")
    for call in (capsim.load, capsim.run, capsim.validate):
        with pytest.raises(capsim.InputError, match=r"is not valid UTF-8"):
            call(name)
    with pytest.raises(capsim.InputError, match=r"scene = .*is not valid UTF-8"):
        capsim.run(pathlib.Path(name))
    with pytest.raises(capsim.InputError, match=r"set = .*is not valid UTF-8"):
        capsim.load(SCENE, set={"run.name": os.fsdecode(b"\xfe")})
    with pytest.raises(capsim.InputError, match=r"set = .*is not valid UTF-8"):
        capsim.load(SCENE, set=["run.name=" + os.fsdecode(b"\xfe")])
    with pytest.raises(capsim.InputError, match=r"set\['control.x'\] = .*is not valid UTF-8"):
        capsim.load(SCENE, set={"control.x": ["a", os.fsdecode(b"\xfe")]})
    bad = os.fsdecode(b"params.\xff")
    with pytest.raises(capsim.InputError, match=r"param = .*is not valid UTF-8"):
        capsim.sweep(SCENE, param=bad, range=(0.5, 0.6), steps=2)
    with pytest.raises(capsim.InputError, match=r"param = .*is not valid UTF-8"):
        capsim.continue_(SCENE, bad, 0.5, 0.6)
    # A path given as bytes reads as the file system decodes it.
    p = tmp_path / "s.toml"
    p.write_text((capsim_root() / "scenes" / f"{SCENE}.toml").read_text())

    class BytesPath(os.PathLike):
        def __fspath__(self):
            return os.fsencode(p)

    assert capsim.load(BytesPath()).name == SCENE


@pytest.mark.parametrize("bad", [None, 5, 1.5, ["paper-fig3"]])
def test_a_scene_that_is_not_a_name_or_path_is_a_type_error(bad):
    # None and 5 were looked up as scenes `None` and `5`.
    for call in (capsim.load, capsim.run, capsim.validate):
        with pytest.raises(TypeError, match="must be a scene's name or a path"):
            call(bad)
    with pytest.raises(TypeError, match="must be a scene's name or a path"):
        capsim.continue_(bad, "params.rho", 0.5, 0.6)


def test_set_values_are_formatted_by_type():
    with pytest.raises(TypeError, match=r"set\['params.rho'\] = None"):
        capsim.load("paper-fig3", set={"params.rho": None})
    import numpy as np
    t = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]
    for given in (t, tuple(t), np.array(t)):
        s = capsim.load("table1-tracking", set={"control.t_s": given})
        assert s.sets == ["control.t_s=[0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]"]
    s = capsim.load("paper-fig3", set={"params.rho": np.asarray(1.5)})
    assert s.sets == ["params.rho=1.5"]
    s = capsim.load(s, set={"params.mu": 0.2})
    assert s.sets == ["params.rho=1.5", "params.mu=0.2"]
    assert capsim._fmt_value(np.bool_(True)) == "true"
    assert capsim._fmt_value(["a", 1]) == '["a", 1]'


def test_a_scene_is_read_only_so_it_cannot_skip_loads_checks():
    # s.sets = [1] and s.source = "\ud800" went past load's checks into the next call,
    # and an edited params dict looked as if it changed the model.
    s = capsim.load("paper-fig3", set={"params.rho": 0.9})
    for field, value in (("sets", [1]), ("source", "\ud800"), ("params", {}), ("extra", 1)):
        with pytest.raises(AttributeError):
            setattr(s, field, value)
    s.sets.append("params.rho=5")
    s.params["dimensionless"]["rho"] = 5.0
    assert s.sets == ["params.rho=0.9"]
    assert s.params["dimensionless"]["rho"] == 0.9
    assert capsim.run(s).summary == capsim.run("paper-fig3", set="params.rho=0.9").summary


def test_a_scene_is_made_by_loading_it_only():
    # The constructor took its fields: Scene("paper-fig3", ["params.rho=5"],
    # {"dimensionless": {"rho": 0.1}}) said rho = 0.1, Scene("nope", [], {}) was accepted.
    with pytest.raises(TypeError):
        capsim.Scene("paper-fig3", ["params.rho=5"], {"dimensionless": {"rho": 0.1}})
    with pytest.raises(capsim.SceneError, match="unknown scene `nope`"):
        capsim.Scene("nope")
    s = capsim.Scene("paper-fig3", set={"params.rho": 5})
    assert s.params["dimensionless"]["rho"] == 5
    assert s.params == capsim.load("paper-fig3", set={"params.rho": 5}).params


def test_continue_and_validate_take_a_scene_as_run_and_sweep_do():
    scene = capsim.load("paper-fig3", set={"params.mu": 0.3})
    branch = capsim.continue_(scene, "params.rho", 0.9, 0.95, transient=50)
    same = capsim.continue_("paper-fig3", "params.rho", 0.9, 0.95, transient=50,
                            set={"params.mu": 0.3})
    assert branch == same and branch["branch"]["value"][0] == 0.9
    assert capsim.validate(capsim.load("paper-fig6-rho0.9"))["failures"] == []


def test_sweep_takes_transient_auto_as_the_cli_does(cli, tmp_path):
    args = dict(param="params.rho", range=(0.8, 1.0), steps=3, record=5)
    sw = capsim.sweep("paper-fig3", transient="auto:400", **args)
    out = tmp_path / "auto"
    cli("sweep", "paper-fig3", "--param", "params.rho", "--range", "0.8:1.0", "--steps", "3",
        "--record", "5", "--transient", "auto:400", "--out", str(out))
    import csv
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert [int(r["transient_periods"]) for r in rows] == list(sw.table["transient_periods"])
    assert max(sw.table["transient_periods"]) < 400
    for bad in ("auto:0", "sometimes", "auto:x"):
        with pytest.raises(capsim.InputError, match="auto:CAP"):
            capsim.sweep("paper-fig3", transient=bad, **args)
    with pytest.raises(capsim.InputError, match="only with engine"):
        capsim.sweep("paper-fig3", transient="auto", engine="rapier", **args)


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: capsim.run(SCENE, engine=5), 'engine = 5: must be a str, "ode", "rapier" or "both"'),
        (lambda: capsim.sweep("paper-fig3", param=5), "param = 5: must be a str"),
        (lambda: capsim.sweep("paper-fig3", param="params.rho", engine=None), "engine = None"),
        (lambda: capsim.continue_("paper-fig3", None, 0.78, 0.79), "param = None: must be a str"),
    ],
)
def test_a_text_argument_that_is_not_text_is_a_type_error_naming_it(call, needle):
    # The extension's own message named neither the argument nor what it takes.
    with pytest.raises(TypeError) as e:
        call()
    assert needle in str(e.value)


def test_set_values_that_are_no_scene_value_are_type_errors_naming_the_key():
    import numpy as np

    # np.datetime64("2020") went in as rho = 2020, np.timedelta64(3) as 3 s
    # whatever its unit; a list holding itself raised RecursionError.
    loop = [1.0]
    loop.append(loop)
    for key, v, needle in [
        ("params.rho", np.datetime64("2020"), "a date or a duration"),
        ("run.duration_s", np.timedelta64(3), "a date or a duration"),
        ("run.duration_s", np.timedelta64(3, "ms"), "a date or a duration"),
        ("control.t_s", loop, "nested deeper than 8"),
    ]:
        with pytest.raises(TypeError) as e:
            capsim.load("paper-fig6-rho0.9", set={key: v})
        assert f"set[{key!r}]" in str(e.value) and needle in str(e.value)


def test_set_keys_are_text_and_values_numbers_bools_text_or_lists():
    # A key 1 was looked up as the table `1`; bytes went in as "b'1.5'",
    # complex as "(1+2j)".
    for bad in [{1: 2}, {None: 1}, {("params", "rho"): 1}]:
        with pytest.raises(TypeError, match='must be a str "section.key"'):
            capsim.load("paper-fig3", set=bad)
    for value in [b"1.5", 1 + 2j, object()]:
        with pytest.raises(TypeError, match="give a number, a bool, a str or a list"):
            capsim.load("paper-fig3", set={"params.rho": value})
    from decimal import Decimal
    from fractions import Fraction

    for value in [Decimal("1.5"), Fraction(3, 2)]:
        s = capsim.load("paper-fig3", set={"params.rho": value})
        assert s.params["dimensionless"]["rho"] == 1.5
    # A whole one is a whole number, as count keys take (2.0 was refused).
    for value in [Decimal(2), Fraction(4, 2)]:
        s = capsim.load("paper-fig3", set={"engine.substeps": value})
        assert s.params["engine"]["substeps"] == 2


def test_a_long_computation_warns_with_its_estimate_first():
    import warnings

    # The CLI prints these as notes before the work; Python said nothing.
    # As errors, the warnings stop each call before its work.
    with warnings.catch_warnings():
        warnings.simplefilter("error", capsim.CostWarning)
        with pytest.raises(capsim.CostWarning, match="about .* of solving .100000 points"):
            capsim.sweep("paper-fig3", param="params.rho", range=(0.5, 1), steps=100000)
        with pytest.raises(capsim.CostWarning, match="a stiff scene"):
            capsim.run("paper-fig3", set={"params.v": 1e6})
        with pytest.raises(capsim.CostWarning, match="of solving .the branch"):
            capsim.continue_("paper-fig3", "params.v", 1.4, 1e6)
        # A short one does not warn.
        capsim.sweep("paper-fig3", param="params.rho", range=(0.5, 1), steps=2, transient=5)


def test_control_characters_in_names_are_escaped_in_messages():
    # Printing the message sent the raw ESC to the terminal; the continued
    # key was named as the --set the continuation makes of it.
    cases = [
        (lambda: capsim.run("paper-fig3", engine="ode\x00\x1b[31m"), "engine `ode\\u{0}\\u{1b}[31m`"),
        (lambda: capsim.load("paper-fig3\x1bx"), "unknown scene `paper-fig3\\u{1b}x`"),
        (lambda: capsim.continue_("paper-fig3", "params.rho\x1b", 0.77, 0.78),
         "param = params.rho\\u{1b}: a key is one line of text"),
        (lambda: capsim.sweep("paper-fig3", param="params.rho\x1b", range=(0.5, 1), steps=2),
         "param = params.rho\\u{1b}: a key is one line of text"),
        (lambda: capsim.continue_("paper-fig3", "", 0.77, 0.78), 'param = "": continue'),
    ]
    for call, start in cases:
        with pytest.raises(capsim.CapsimError) as e:
            call()
        assert str(e.value).startswith(start), str(e.value)
        assert "\x1b" not in str(e.value) and "\x00" not in str(e.value)


def test_audit_inputs_are_refused_as_input_errors_with_one_mention():
    import decimal
    import fractions

    import numpy as np

    # A bad end names the key once (it was named three times), as the CLI does.
    with pytest.raises(capsim.InputError) as e:
        capsim.continue_("paper-fig3", "params.rho", -1.0, 0.5)
    assert str(e.value) == "params.rho with from_ -1: -1 must be >= 0"
    # A 0-d array of bools is a bool, not the number 1.0.
    with pytest.raises(capsim.InputError, match="from_ = "):
        capsim.continue_("paper-fig3", "params.rho", np.array(True), 1.001, transient=5)
    with pytest.raises(capsim.InputError, match="period_tol = "):
        capsim.sweep("paper-fig3", param="params.rho", range=(0.5, 0.6), steps=2,
                     transient=0, record=1, period_tol=np.array(True))
    # Numbers a float cannot hold, or that read as 0, are refused naming the key.
    for v, says in [
        (decimal.Decimal("sNaN"), "not a number a scene can take"),
        (fractions.Fraction(10**400, 3), "beyond the range of a float"),
        (10**400, "beyond the range of a float"),
        (decimal.Decimal("1E+400"), "beyond the range of a float"),
        (np.longdouble("1e-400"), "too small to compute with"),
        (decimal.Decimal("1e-400"), "too small to compute with"),
        (fractions.Fraction(1, 10**400), "too small to compute with"),
    ]:
        with pytest.raises(capsim.InputError) as e:
            capsim.load("paper-fig3", set={"params.rho": v})
        assert str(e.value).startswith("set['params.rho'] = ") and says in str(e.value), v
    with pytest.raises(capsim.SceneError, match="too small to compute with"):
        capsim.load("paper-fig3", set={"params.rho": "1e-400"})
    # A sweep whose section points would not fit in memory is refused up front.
    with pytest.raises(capsim.InputError, match="section points in memory"):
        capsim.sweep("paper-fig3", param="params.rho", range=(0.5, 1.0), steps=10**6,
                     transient=0, record=1000)
    # A bytes path is a path, as a PathLike over bytes is.
    assert capsim.load(os.fsencode("paper-fig3")).name == "paper-fig3"


def test_a_failed_continuation_has_the_simulation_error_attributes():
    with pytest.raises(capsim.SimulationError) as e:
        capsim.continue_("paper-fig3", "params.rho", 0.1, 5.0, transient=0)
    assert (e.value.engine, e.value.scene) == (None, None)
    assert e.value.tau is None or isinstance(e.value.tau, float)


def test_a_runs_mode_and_switch_arrays_are_read_only():
    import copy
    import pickle

    r = capsim.run("paper-fig6-rho0.9", set={"run.duration_periods": 1})
    fresh = pickle.loads(pickle.dumps(r))
    repr(r)  # (reads the trace: its mode strings are cached, and pickled with it)
    for back in (r, fresh, pickle.loads(pickle.dumps(r)), copy.deepcopy(r)):
        for a in (back.mode_code, *back.switch_arrays, back.trace["mode"], back.trace["x_m"]):
            with pytest.raises(ValueError):
                a[0] = a[0]
    assert len(r.switches) == len(r.switch_arrays[0])
