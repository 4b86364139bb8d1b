#!/usr/bin/env bash
# An independent check of where `capsim continue` locates events on paper-fig3
# (docs/continuation.md, What it finds): caps.c, a solver written from
# docs/model.md alone (RK4 on a fixed grid, guards by root finding on the step
# length, Newton on the stroboscopic map, Richardson-extrapolated central
# difference Jacobians), finds each event's parameter value by secant and
# bisection on its own test function; capsim's continuations give theirs.
# Needs a C compiler, Python 3 (standard library) and the release binary:
#   cargo build --release && bash scripts/bifurcation-check/run_all.sh [OUT_DIR]
# About 20 s on one core. Prints each event's two values and their difference
# (in the session that added it: at most 3.2e-10, a grazing point; the fold at the
# pitchfork 2.8e-12, fitted; the branch point there 4e-11).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/target/bifurcation-check}"
C="${CAPSIM:-$root/target/release/capsim}"
P="${PYTHON:-python3}"
mkdir -p "$out" && cd "$out"
cc -O2 -Wall -o caps "$here/caps.c" -lm
R=rho=0.5081632653061224
N=N=16000
# The reference: the last ROOT line of each search. Starting guesses near each
# orbit's section point (theta, theta', X'); `kind`: 1 the q = |D| - mu n of
# the first X' = 0 crossing that turns into a stick, 3 det(G' + I) of the
# half-period map on the symmetric orbit, 2 det(P' - I), 4 det(P' + I).
ref() { ./caps root "$@" | grep ROOT | tail -1 | awk '{print $4}'; }
{
  echo "grazing rigid $(ref 6.1710e-01 4.8373e-01 9.578e-02 1 1 2 rho 0.783 0.784 $N)"
  echo "grazing paper $(ref 6.163e-01 4.8364e-01 9.555e-02 1 1 1 rho 0.7834 0.7836 $N paper=1)"
  echo "pitchfork rigid $(ref -4.783e-01 4.7445e-01 9.6788e-02 1 3 0 rho 1.0 1.01 del2e-4 rich $N)"
  echo "pitchfork paper $(ref -4.8819e-01 5.0468e-01 1.0181e-01 1 3 0 rho 1.0 1.01 del2e-4 rich $N paper=1)"
  echo "period-doubling rigid $(ref 1.0710374085 0.3381998025 0.0349002640 1 4 0 v 0.405 0.400 $R del2e-4 rich $N)"
} > reference.txt
# A second estimate of the pitchfork without a Jacobian: the moving orbit's
# travel per period squared, extrapolated to zero (fitpf.py, k = 2..6).
./caps scan -0.3150795448 0.4842549546 0.1064601371 1 6 0 rho 1.0050 1.0054 8 > travel_rigid.txt
"$P" "$here/fitpf.py" travel_rigid.txt > travel_rigid_root.txt
# capsim's events.
c() { $C continue paper-fig3 "$@" >/dev/null 2>&1; }
c --param params.rho --from 0.77 --to 0.80 --out runs/graze
c --param params.rho --from 0.77 --to 0.80 --set model.normal_force=paper --out runs/graze_paper
c --param params.rho --from 1.5 --to 0.95 --out runs/sym
c --param params.rho --from 1.5 --to 0.95 --set model.normal_force=paper --out runs/sym_paper
c --param params.rho --from 0.95 --to 1.1 --out runs/moving
c --param params.rho --from 0.95 --to 1.1 --set model.normal_force=paper --out runs/moving_paper
c --param params.v --from 0.45 --to 0.36 --set "params.$R" --out runs/pd
"$P" - <<'PY'
import csv
ref = {}
for line in open("reference.txt"):
    kind, nf, value = line.split()
    ref[(kind, nf)] = float(value)
def first(run, kind):
    rows = [r for r in csv.DictReader(open(f"runs/{run}/events.csv")) if r["kind"] == kind]
    return float(rows[0]["value"])
pairs = [
    ("grazing (a stick phase appears)", ("grazing", "rigid"), "graze", "grazing"),
    ("grazing (a stick phase appears)", ("grazing", "paper"), "graze_paper", "grazing"),
    ("pitchfork, on the symmetric orbit", ("pitchfork", "rigid"), "sym", "branch-point"),
    ("pitchfork, on the symmetric orbit", ("pitchfork", "paper"), "sym_paper", "branch-point"),
    ("pitchfork, on the moving orbit", ("pitchfork", "rigid"), "moving", "fold"),
    ("pitchfork, on the moving orbit", ("pitchfork", "paper"), "moving_paper", "fold"),
    ("period doubling in v (rho = 0.50816...)", ("period-doubling", "rigid"), "pd", "period-doubling"),
]
worst = 0.0
print(f"{'event':42} {'normal force':12} {'reference':>18} {'capsim':>18} {'capsim - ref':>12}")
for what, key, run, kind in pairs:
    r, c = ref[key], first(run, kind)
    worst = max(worst, abs(c - r))
    print(f"{what:42} {key[1]:12} {r:18.12f} {c:18.12f} {c - r:12.1e}")
k6 = open("travel_rigid_root.txt").read().split()[-1]
print(f"pitchfork (rigid) from the travel per period extrapolated to zero: {k6}")
print(f"WORST |capsim - reference| = {worst:.1e}")
PY
