"""capsim.validate is `capsim validate NAME`: the case's metrics.json."""

import capsim
from conftest import read_json

SCENE = "paper-fig6-rho0.9"


def test_validate_equals_cli_metrics_json(cli, tmp_path):
    r = cli("validate", SCENE, "--set", "run.duration_periods=3", "--out", tmp_path)
    assert "status `unchecked`" in r.stderr  # with overrides: no tolerances apply
    result = capsim.validate(SCENE, set={"run.duration_periods": 3})
    assert result == read_json(tmp_path / SCENE / "metrics.json")
    assert result["failures"] == [] and result["set"] == ["run.duration_periods=3"]
    # The rigid-body engine follows the rigid normal force closely over 3 periods.
    assert result["vs_rigid"]["max_theta_rad"] < 1e-3
