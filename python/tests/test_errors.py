"""Every error class the CLI reports is raised from Python as its exception,
with the CLI's message (its stderr line minus `error: `) and, where the
library knows them, the file, line, column, key and --set argument."""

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
    sets = ["ode.max_step=1e-300", "run.duration_periods=1"]
    msg = cli_error(cli, ["run", SCENE, "--out", tmp_path, *sum((["--set", s] for s in sets), [])], 1)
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
