"""What calling capsim.run from Python costs next to the solve inside the CLI.

    python python/bench_run.py [--rounds 7] [--repeats 31]

The CLI side is `capsim bench ode --repeats N` (the binary in target/release,
or $CAPSIM_BIN): its line "with the trace sampled every 0.010 s (no I/O)" is
the ODE solve of paper-fig6-rho0.9 (100 periods, rtol 1e-10) with the trace
sampled, no scene loading, no summary. The Python side is the whole
`capsim.run("paper-fig6-rho0.9")`: loading and validating the scene, the
same solve, Summary::of, and the trace as NumPy arrays.

The machine is shared, so rounds alternate (CLI, Python, CLI, Python, ...)
and each side's figure is the median over all rounds of per-round medians.
A benchmark, not a test: it prints numbers and asserts nothing.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import time
from pathlib import Path

import capsim

SCENE = "paper-fig6-rho0.9"
REPO = Path(__file__).resolve().parents[1]
LINE = re.compile(r"with the trace sampled every .*: ([0-9.]+) ms")


def cli_median_ms(exe: str, repeats: int) -> float:
    out = subprocess.run([exe, "bench", "ode", "--repeats", str(repeats)], capture_output=True,
                         text=True, check=True).stdout
    m = LINE.search(out)
    if not m:
        raise SystemExit(f"unexpected `capsim bench ode` output:\n{out}")
    return float(m.group(1))


def python_median_ms(repeats: int) -> float:
    capsim.run(SCENE)  # warm-up, as the CLI bench does
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        capsim.run(SCENE)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--repeats", type=int, default=31)
    a = ap.parse_args()
    exe = os.environ.get("CAPSIM_BIN", str(REPO / "target" / "release" / "capsim"))
    s = capsim.load(SCENE).params
    assert s["ode"]["rtol"] == 1e-10 and abs(s["duration_tau"] - 100 * s["period_tau"]) < 1e-9, \
        "the bench compares the CLI's 100 periods at rtol 1e-10"
    cli, py = [], []
    for r in range(a.rounds):
        cli.append(cli_median_ms(exe, a.repeats))
        py.append(python_median_ms(a.repeats))
        print(f"round {r + 1}: CLI solve {cli[-1]:.3f} ms, capsim.run {py[-1]:.3f} ms")
    c, p = statistics.median(cli), statistics.median(py)
    print(f"median of {a.rounds} rounds x {a.repeats} repeats: CLI solve {c:.3f} ms, "
          f"capsim.run {p:.3f} ms, ratio {p / c:.3f} ({(p / c - 1) * 100:+.1f} %)")


if __name__ == "__main__":
    main()
