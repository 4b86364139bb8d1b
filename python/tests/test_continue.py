"""capsim.continue_ is `capsim continue`: the same branch.csv and events.csv."""

import capsim
from conftest import read_csv


def test_continue_equals_cli_files(cli, tmp_path):
    args = ["paper-fig3", "--param", "params.rho", "--from", "0.78", "--to", "0.79",
            "--sweep-steps", "0", "--out", tmp_path]
    cli("continue", *args)
    res = capsim.continue_("paper-fig3", "params.rho", 0.78, 0.79)
    for name, table in [("branch.csv", res["branch"]), ("events.csv", res["events"])]:
        header, rows = read_csv(tmp_path / name)
        assert list(table) == header, name
        for j, col in enumerate(header):
            cli_col = [r[j] for r in rows]
            got = table[col]
            if got and isinstance(got[0], float):
                assert got == [float(v) for v in cli_col], (name, col)
            else:
                assert got == cli_col, (name, col)
    # Between 0.78 and 0.79 the orbit gains its first stick phase (grazing).
    assert "grazing" in res["events"]["kind"]
    assert all(v == "true" for v in res["branch"]["stable"])
    # It reached --to, so the CLI printed no "continuation stopped early".
    assert res["stopped"] is None
    assert res["note"] is None


def test_a_branch_that_turns_back_says_where_it_ends():
    # Past the pitchfork's fold the branch turns back to from_ (as the CLI
    # notes it).
    res = capsim.continue_("paper-fig3", "params.rho", 0.98, 1.1)
    assert res["stopped"] is None
    assert res["note"].startswith(
        "note: the branch turned back at the fold at params.rho = 1.005477561"
    ), res["note"]
    assert "on the from_ side: to = 1.1 is not on it" in res["note"], res["note"]


def test_continue_bad_range_is_a_value_error():
    import pytest

    with pytest.raises(ValueError):
        capsim.continue_("paper-fig3", "params.rho", 0.8, 0.8)


def test_continue_takes_params_keys_only():
    import pytest

    # The periodic orbit does not move with a run. key: refused, as the CLI does.
    with pytest.raises(ValueError, match="a key under \\[params\\]"):
        capsim.continue_("paper-fig3", "run.duration_periods", 10, 20)


def test_continue_refuses_what_the_cli_refuses_before_the_work():
    import pytest

    # An override of the continued key would be lost; a key that changes
    # nothing gave a flat branch; an end whose orbit is 1e12 periods long.
    with pytest.raises(capsim.InputError, match="the continuation sets params.rho"):
        capsim.continue_("paper-fig3", "params.rho", 1.0, 2.0, set={"params.rho": 2})
    flat = {"params.mu_forward": 0.01, "params.mu_backward": 0.02}
    with pytest.raises(ValueError, match="params.mu changes nothing in this scene"):
        capsim.continue_("paper-fig3", "params.mu", 0.01, 0.02, set=flat)
    with pytest.raises(ValueError, match="at the parameter value 1e-12"):
        capsim.continue_("paper-fig3", "params.omega", 1.7, 1e-12, transient=5)
