"""What calling capsim.run from Python costs next to the solve inside the CLI.

    python python/bench_run.py [--pairs 301] [--rounds 9]

The solve is what `capsim bench ode` times on its line "with the trace
sampled every 0.010 s (no I/O)": `capsim::ode::run` on paper-fig6-rho0.9
(100 periods, rtol 1e-10), the model loaded beforehand, no summary, no I/O.

1. In one process, pairs alternate: the solve alone (the same library
   function, timed in Rust by `capsim._capsim.bench_solve`) and the whole
   `capsim.run("paper-fig6-rho0.9")` (loading and validating the scene, the
   solve, Summary::of, the trace as NumPy arrays). Neighbouring calls see
   the same machine load, so the ratio of the medians is the cost of the
   Python call itself. Timed twice: by the calling thread's CPU time (the
   solve runs on that thread with the GIL released; CPU time does not count
   the time other processes hold the cores, which dominates wall time on a
   shared machine) and by wall time.
2. For reference, `capsim bench ode` itself (the CLI binary in
   target/release or $CAPSIM_BIN), alternated with rounds of capsim.run:
   on a shared machine these drift with its load, so the ratio is taken
   per round (each Python round right after its CLI round) and its median
   quoted.

3. By instructions, which the machine's load does not change: `--calls
   MODE N` makes N calls of MODE ("solve", "run" or "none") after one warm-up
   of each and exits, for counting under valgrind:

       for m in none solve run; do
         valgrind --tool=callgrind --callgrind-out-file=/tmp/cg.$m \
           python python/bench_run.py --calls $m 10 2>&1 | grep Collected
       done

   (run − none) / N against (solve − none) / N is the call's cost per run.

A benchmark, not a test: it prints medians and asserts nothing.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

# This script sits next to the package's source (python/capsim/, without the
# compiled module): import the installed package, not that directory.
_HERE = str(Path(__file__).resolve().parent)
sys.path[:] = [p for p in sys.path if str(Path(p or ".").resolve()) != _HERE]
import capsim  # noqa: E402
from capsim import _capsim  # noqa: E402

SCENE = "paper-fig6-rho0.9"
REPO = Path(__file__).resolve().parents[1]
LINE = re.compile(r"with the trace sampled every .*: ([0-9.]+) ms")


def timed_run(clock=time.perf_counter) -> float:
    t = clock()
    capsim.run(SCENE)
    return clock() - t


def interleaved(pairs: int, clock):
    _capsim.bench_solve(SCENE, [], 3, clock)
    timed_run(clock)
    solve, run = [], []
    for _ in range(pairs):
        solve.append(_capsim.bench_solve(SCENE, [], 1, clock)[0])
        run.append(timed_run(clock))
    return statistics.median(solve) * 1e3, statistics.median(run) * 1e3


def cli_median_ms(exe: str, repeats: int) -> float:
    out = subprocess.run([exe, "bench", "ode", "--repeats", str(repeats)], capture_output=True,
                         text=True, check=True).stdout
    m = LINE.search(out)
    if not m:
        raise SystemExit(f"unexpected `capsim bench ode` output:\n{out}")
    return float(m.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=301)
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--repeats", type=int, default=31)
    ap.add_argument("--calls", nargs=2, metavar=("MODE", "N"))
    a = ap.parse_args()
    if a.calls:
        mode, n = a.calls[0], int(a.calls[1])
        capsim.run(SCENE)
        _capsim.bench_solve(SCENE, [], 1, time.perf_counter)
        if mode == "solve":
            _capsim.bench_solve(SCENE, [], n, time.perf_counter)
        elif mode == "run":
            for _ in range(n):
                capsim.run(SCENE)
        elif mode != "none":
            raise SystemExit("--calls MODE is solve, run or none")
        return
    p = capsim.load(SCENE).params
    assert p["ode"]["rtol"] == 1e-10 and abs(p["duration_tau"] - 100 * p["period_tau"]) < 1e-9, \
        "the bench compares the CLI's 100 periods at rtol 1e-10"

    for name, clock in [("thread CPU time", time.thread_time), ("wall time", time.perf_counter)]:
        s, r = interleaved(a.pairs, clock)
        print(f"interleaved, {a.pairs} pairs, {name}: solve (capsim::ode::run) {s:.3f} ms, "
              f"capsim.run {r:.3f} ms, ratio {r / s:.3f} ({(r / s - 1) * 100:+.1f} %)")

    exe = os.environ.get("CAPSIM_BIN", str(REPO / "target" / "release" / "capsim"))
    cli, py = [], []
    for _ in range(a.rounds):
        cli.append(cli_median_ms(exe, a.repeats))
        timed_run()
        py.append(statistics.median(timed_run() for _ in range(a.repeats)) * 1e3)
    c, q = statistics.median(cli), statistics.median(py)
    # Each Python round runs right after its CLI round: the ratio per round
    # sees one machine load; its median is what to quote.
    per_round = sorted(y / x for x, y in zip(cli, py))
    print(f"CLI `capsim bench ode` vs capsim.run, {a.rounds} alternating rounds x {a.repeats}: "
          f"{c:.3f} ms vs {q:.3f} ms; ratio per round: median {statistics.median(per_round):.3f} "
          f"(min {per_round[0]:.3f}, max {per_round[-1]:.3f}); rounds: CLI "
          + ", ".join(f"{x:.2f}" for x in cli) + "; Python " + ", ".join(f"{x:.2f}" for x in py))


if __name__ == "__main__":
    main()
