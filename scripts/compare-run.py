"""Two capsim binaries, whole `capsim run` processes in alternation.

    python3 scripts/compare-run.py OLD_CAPSIM NEW_CAPSIM [--pairs 100] [--dir /dev/shm/capsim-compare]
                                   [--set KEY=VALUE ...] [--command 'man']

Runs `run paper-fig6-rho0.9 -q` at `bench run`'s problem (100 periods, rtol
1e-10, trace.csv written) with each binary in turn, each into a fresh output
directory, the order swapped every pair so that both see the same machine
load. Prints each binary's median wall time and the median of the per-pair
ratios NEW/OLD: on a shared machine the load drifts by tens of per cent over
a minute, and the per-pair ratio is what survives it. A measurement, not a
test. `--set` adds an override to the problem (e.g. `--set
run.output_interval_s=0.001`: a trace ten times denser, where the writer
rather than the solve sets the pace). `--timings` also passes `--timings`
to each run and prints both binaries' median of every stage it reports
(both must know the flag), side by side, with the number of trace.csv
batches the engine's thread formatted itself (the writer thread behind).
`--pipe` runs each as a shell pipeline does, `capsim ... 2>&1 | cat`: the
reader starts with it and takes the other processor for a while, which is
when the kernel used to put trace.csv's writer thread on the engine's
processor for the whole run (with `--timings`, the runs where the engine's
thread formatted more than half of the batches are counted). `--command`
times another subcommand that writes into `--out DIR` instead of the run,
e.g. `--command man` (every man page into a new directory).
"""

from __future__ import annotations

import argparse
import pathlib
import shlex
import shutil
import statistics
import subprocess
import sys
import time

PROBLEM = ["run", "paper-fig6-rho0.9", "-q", "--set", "ode.rtol=1e-10",
           "--set", "run.duration_periods=100"]


def one(binary: str, out: pathlib.Path, sets: list[str], timings: bool = False,
        pipe: bool = False, problem: list[str] = PROBLEM):
    """Wall time of one whole process into `out` (s), the directory removed
    after, and with `timings` its stages: {stage: ms} from `--timings`;
    with `pipe`, through `2>&1 | cat` (the shell's time included)."""
    extra = [arg for s in sets for arg in ("--set", s)] + (["--timings"] if timings else [])
    cmd = [binary, *problem, *extra, "--out", str(out)]
    start = time.perf_counter()
    if pipe:
        r = subprocess.run(["bash", "-c", 'set -o pipefail; "$@" 2>&1 | cat', "bash", *cmd],
                           check=True, stdout=subprocess.PIPE, text=True)
        r.stderr = r.stdout
    else:
        r = subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                           text=True)
    elapsed = time.perf_counter() - start
    shutil.rmtree(out)
    stages = {}
    for line in r.stderr.splitlines():
        ms, sep, what = line.strip().partition(" ms  ")
        if sep:
            stages[what] = float(ms)
        # "ode: N of trace.csv's M batches formatted on the engine's thread ..."
        engine, sep, rest = line.partition(": ")
        words = rest.split()
        if sep and len(words) > 4 and words[1:3] == ["of", "trace.csv's"] and words[0].isdigit():
            stages[f"{engine}: batches the engine formatted"] = float(words[0])
            stages[f"{engine}: runs with most batches on it"] = float(2 * int(words[0]) > int(words[3]))
    return elapsed, stages


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--pairs", type=int, default=100)
    ap.add_argument("--dir", default="/dev/shm/capsim-compare")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--timings", action="store_true")
    ap.add_argument("--pipe", action="store_true")
    ap.add_argument("--command", help="a subcommand and its arguments, timed instead of the run")
    a = ap.parse_args()
    problem = shlex.split(a.command) if a.command else PROBLEM
    if a.command and (a.set or a.timings):
        ap.error("--set and --timings are for the run, not for --command")
    if a.pairs < 1:
        ap.error("--pairs must be at least 1")
    root = pathlib.Path(a.dir)
    root.mkdir(parents=True, exist_ok=True)
    binaries = [a.old, a.new]
    for b in binaries:  # warm-up: both binaries in the page cache
        one(b, root / "warm", a.set, problem=problem)
    times: dict[str, list[float]] = {b: [] for b in binaries}
    stages: dict[str, dict[str, list[float]]] = {}
    for i in range(a.pairs):
        order = binaries if i % 2 == 0 else binaries[::-1]
        for b in order:
            t, st = one(b, root / f"pair{i}-{binaries.index(b)}", a.set, a.timings, a.pipe,
                        problem)
            times[b].append(t)
            for what, ms in st.items():
                stages.setdefault(what, {o: [] for o in binaries})[b].append(ms)
    for b in binaries:
        print(f"{statistics.median(times[b]) * 1e3:8.3f} ms  {b}")
    ratios = [n / o for o, n in zip(times[a.old], times[a.new])]
    print(f"median per-pair ratio new/old over {a.pairs} pairs: {statistics.median(ratios):.3f}")
    if stages:
        print("median ms of each --timings stage:      old       new")
        for what, by in stages.items():
            # A count of runs is summed, every other line is a median.
            agg = sum if what.endswith("runs with most batches on it") else statistics.median
            cells = [f"{agg(by[b]):9.3f}" if by[b] else "        -" for b in binaries]
            print(f"  {what[:38]:38s} {cells[0]} {cells[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
