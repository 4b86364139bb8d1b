"""`capsim bench run` of two binaries in alternating rounds: each binary's
process time, sampled solve and their ratio, median and range over the rounds.

    TMPDIR=/dev/shm python3 scripts/bench-run-rounds.py OLD_CAPSIM NEW_CAPSIM [--rounds 8] [--repeats 31]

One `bench run` gives the medians of its own alternating repeats, but on a
shared machine the load drifts between runs by tens of per cent, and with it
the ratio (1.49 to 1.65 for one binary within a minute here). Rounds that
alternate the two binaries see the same drift; the median over rounds is the
figure to quote. A measurement, not a test.
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import sys

PROCESS = re.compile(r"whole process, into a new directory: ([0-9.]+) ms")
SAMPLED = re.compile(r"the solve with the trace sampled \(no I/O\): ([0-9.]+) ms")


def one(binary: str, repeats: int) -> tuple[float, float]:
    """(process ms, sampled solve ms) of one `bench run`."""
    out = subprocess.run([binary, "bench", "run", "--repeats", str(repeats)],
                         check=True, capture_output=True, text=True).stdout
    p, s = PROCESS.search(out), SAMPLED.search(out)
    if not (p and s):
        sys.exit(f"{binary} bench run: output not understood:\n{out}")
    return float(p.group(1)), float(s.group(1))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=8)
    ap.add_argument("--repeats", type=int, default=31)
    a = ap.parse_args()
    if a.rounds < 1:
        ap.error("--rounds must be at least 1")
    binaries = [a.old, a.new]
    got: dict[str, list[tuple[float, float]]] = {b: [] for b in binaries}
    for i in range(a.rounds):
        for b in binaries if i % 2 == 0 else binaries[::-1]:
            got[b].append(one(b, a.repeats))
    print(f"{a.rounds} rounds of `bench run --repeats {a.repeats}`: median (range)")
    for b in binaries:
        p = [x[0] for x in got[b]]
        s = [x[1] for x in got[b]]
        r = [x[0] / x[1] for x in got[b]]
        print(f"  {b}: process {statistics.median(p):.2f} ms ({min(p):.2f}-{max(p):.2f}), "
              f"sampled solve {statistics.median(s):.2f} ms ({min(s):.2f}-{max(s):.2f}), "
              f"process / solve {statistics.median(r):.2f} ({min(r):.2f}-{max(r):.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
