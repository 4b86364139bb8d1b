"""capsim.sweep is `capsim sweep`: the same sweep.csv and poincare.csv
content, for any thread count; Ctrl-C stops it as it stops the CLI."""

import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import capsim
from conftest import REPO, float_column, read_csv, same_bits

# rho from -0.2 (invalid: its row is an error with the scene's message) over
# the paper's period-1 range; short transient so the test stays quick.
ARGS = dict(param="params.rho", range=(-0.2, 2.3), steps=6, transient=20, record=12)
INT_COLUMNS = {"index", "n_points", "k", "transient_periods"}
STR_COLUMNS = {"param", "outcome", "message"}


def cli_sweep(cli, out):
    cli("sweep", "paper-fig3", "--param", ARGS["param"], "--range=-0.2:2.3", "--steps", ARGS["steps"],
        "--transient", ARGS["transient"], "--record", ARGS["record"], "--threads", 2, "--out", out)


def assert_table_equals_csv(table, path):
    header, rows = read_csv(path)
    assert list(table) == header
    for j, name in enumerate(header):
        got = table[name]
        if name in STR_COLUMNS:
            assert list(got) == [r[j] for r in rows], name
        elif name == "period":
            assert [("none" if p is None else str(p)) for p in got] == [r[j] for r in rows]
        elif name in INT_COLUMNS:
            assert got.dtype == np.int64 and list(got) == [int(r[j]) for r in rows], name
        else:
            assert same_bits(got, float_column(rows, j)), name


def test_sweep_equals_cli_files(cli, tmp_path):
    cli_sweep(cli, tmp_path)
    sw = capsim.sweep("paper-fig3", threads=1, **ARGS)
    assert len(sw) == ARGS["steps"] and not sw.interrupted
    assert_table_equals_csv(sw.table, tmp_path / "sweep.csv")
    assert_table_equals_csv(sw.poincare, tmp_path / "poincare.csv")
    outcomes = sw.table["outcome"]
    assert outcomes[0] == "error" and "params.rho" in sw.table["message"][0]
    assert outcomes.count("ok") == ARGS["steps"] - 1
    assert len(sw.poincare["k"]) > 0
    rows = sw.rows()
    assert rows[1]["param"] == "params.rho" and isinstance(rows[1]["value"], float)


def test_sweep_defaults_come_from_the_scene():
    sw = capsim.sweep("paper-fig3", steps=3, transient=2, record=3, threads=2, shard=(1, 3))
    # paper-fig3's [sweep]: params.rho over [0, 5.1]; shard 1 of 3 is the middle value.
    assert sw.param == "params.rho" and list(sw.table["value"]) == [2.55]


def test_ctrl_c_interrupts_a_sweep():
    """SIGINT to a Python process inside a long sweep: KeyboardInterrupt is
    raised at once (the points in progress are left out), and carries the
    finished ones."""
    script = textwrap.dedent(
        """
        import os, signal, sys, threading, capsim
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            capsim.sweep("paper-fig3", steps=2000, threads=1)
        except KeyboardInterrupt as e:
            sw = e.sweep
            print("interrupted", len(sw), sw.interrupted, list(sw.table["index"]) == list(range(len(sw))))
            sys.exit(130)
        print("finished")
        """
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert r.returncode == 130, r.stdout + r.stderr
    word, n, flag, ordered = r.stdout.split()
    # 2000 points take minutes; the interrupt stops it after a few.
    assert word == "interrupted" and int(n) < 2000 and flag == "True" and ordered == "True"


def seconds_to_interrupt(call: str, after_s: float) -> float:
    """Run `call` (Python source) in a fresh process, SIGINT it `after_s` in,
    and return how long the call took to raise KeyboardInterrupt."""
    script = textwrap.dedent(
        f"""
        import os, signal, sys, threading, time, capsim
        threading.Timer({after_s}, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        t0 = time.monotonic()
        try:
            {call}
        except KeyboardInterrupt:
            print("interrupted", time.monotonic() - t0)
            sys.exit(130)
        print("finished", time.monotonic() - t0)
        """
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert r.returncode == 130, r.stdout + r.stderr
    word, seconds = r.stdout.split()
    assert word == "interrupted", r.stdout
    return float(seconds)


@pytest.mark.parametrize("engine, periods", [("ode", 300000), ("rapier", 3000)])
def test_ctrl_c_interrupts_a_run(engine, periods):
    """SIGINT inside a long run (about a minute): the engine stops at its
    next step and KeyboardInterrupt is raised."""
    call = (f'capsim.run("paper-fig6-rho0.9", engine="{engine}", '
            f'set={{"run.duration_periods": {periods}, "run.output_interval_s": 1.0}})')
    assert seconds_to_interrupt(call, 1.0) < 30


def test_ctrl_c_interrupts_a_validation():
    """SIGINT inside a long cross-check (rapier then the ODE twice, about a
    minute): the running engine stops at its next step."""
    call = 'capsim.validate("paper-fig6-rho0.9", set={"run.duration_periods": 3000})'
    assert seconds_to_interrupt(call, 1.0) < 30


def test_ctrl_c_interrupts_a_continuation():
    """SIGINT inside a long continuation (the period-2 branch of
    docs/continuation.md: 1061 points, 2.5 s here): it ends at its next
    branch point and KeyboardInterrupt is raised."""
    call = ('capsim.continue_("paper-fig3", "params.v", 0.37, 0.41, period=2, '
            'set={"params.rho": 0.5081632653061224})')
    assert seconds_to_interrupt(call, 0.3) < 2.0


def test_ctrl_c_interrupts_a_continuations_transient():
    """SIGINT inside a continuation's long transient (100000 periods, ~8 s
    here): it stops at the integrator's next step, not at the first branch
    point after the transient."""
    call = 'capsim.continue_("paper-fig3", "params.rho", 0.9, 0.95, transient=100000)'
    assert seconds_to_interrupt(call, 0.5) < 2.0


def test_a_range_with_equal_ends_and_many_steps_is_refused():
    import pytest

    # It computed one point three times (the CLI refuses it too).
    with pytest.raises(capsim.InputError, match="the ends are equal"):
        capsim.sweep("paper-fig3", param="params.rho", range=(1.0, 1.0), steps=3)
    # Or a few doubles apart: 1000 points held 2 values.
    with pytest.raises(capsim.InputError, match="only 2 different numbers lie on that range"):
        capsim.sweep("paper-fig3", param="params.rho", range=(1.0, 1.0 + 2**-52), steps=1000)


def test_bytes_are_not_a_pair_and_run_keys_are_not_swept():
    import pytest

    # b"01" was swept as rho = 48, 49 (its bytes); shard=b"\x01\x02" as (1, 2).
    for rng in [b"01", bytearray(b"\x00\x05"), memoryview(b"01"), "01"]:
        with pytest.raises(capsim.InputError, match="must be a pair \\(FROM, TO\\)"):
            capsim.sweep("paper-fig3", param="params.rho", range=rng, steps=2)
    with pytest.raises(capsim.InputError, match="must be a pair \\(I, N\\)"):
        capsim.sweep("paper-fig3", param="params.rho", range=(0.5, 1), steps=2, shard=b"\x01\x02")
    # A sweep sets each point's run: a sweep over run.duration_periods gave
    # the same row at every value.
    with pytest.raises(capsim.InputError, match="\\[run\\] keys change nothing"):
        capsim.sweep("paper-fig3", param="run.duration_periods", range=(5, 10), steps=2)
    # A key is read as --set reads it, and so written back (it kept its spaces).
    sw = capsim.sweep("paper-fig3", param=" params.rho ", range=(0.5, 1), steps=2, transient=5,
                      record=3)
    assert sw.param == "params.rho" and set(sw.table["param"]) == {"params.rho"}


def test_ctrl_c_interrupts_a_continuations_first_newton_solve():
    """SIGINT inside the first Newton solve at ode.max_step = 1e-6 (minutes
    for one orbit with its variational equations): it stops at the
    integrator's next step (it went on for minutes: only the transient and
    the branch points looked at the flag)."""
    call = ('capsim.continue_("paper-fig3", "params.rho", 0.77, 0.80, transient=0, '
            'set={"ode.max_step": 1e-6})')
    assert seconds_to_interrupt(call, 1.0) < 3.0
