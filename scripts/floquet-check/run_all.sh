#!/usr/bin/env bash
# An independent check of `capsim continue`'s Floquet multipliers: capsim's
# branches, then floq.py's own map (RK4 from docs/model.md, guards by
# bisection, no capsim code) at points of each branch, its multipliers the
# eigenvalues of a central-difference Jacobian at three steps. Needs the
# release binary and Python with NumPy:
#   cargo build --release && bash scripts/floquet-check/run_all.sh [OUT_DIR]
# Prints, per point, capsim's and these multipliers and their largest
# difference (in the session that added it: 1.9e-8 at most over 33 points).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/target/floquet-check}"
C="${CAPSIM:-$root/target/release/capsim}"
P="${PYTHON:-python3}"
mkdir -p "$out" && cd "$out"
$C continue paper-fig3 --param params.rho --from 0.95 --to 0.5 --out runs/fig3a >/dev/null
$C continue paper-fig3 --param params.rho --from 0.77 --to 0.80 --out runs/fig3b >/dev/null
$C continue paper-fig3 --param params.rho --from 1.5 --to 0.95 --out runs/fig3c >/dev/null
$C continue paper-fig3 --param params.rho --from 0.95 --to 0.6 --set model.normal_force=paper --out runs/fig3paper >/dev/null
$C continue sticking-mu0.1 --param params.rho --from 0.9 --to 1.3 --out runs/stick >/dev/null
# This branch ends early at a grazing (docs/continuation.md, Where a branch ends).
$C continue sticking-mu0.1 --param params.rho --from 0.9 --to 1.0 --set params.mu_static=0.15 --set params.mu_kinetic=0.1 --out runs/musk >/dev/null 2>&1
$C continue paper-fig3 --param params.v --from 0.45 --to 0.36 --set params.rho=0.5081632653061224 --out runs/pd >/dev/null
$C continue paper-fig3 --param params.v --from 0.37 --to 0.41 --period 2 --set params.rho=0.5081632653061224 --out runs/pd2 >/dev/null
ck() { PYTHONPATH="$here" $P "$here/check.py" "$@"; }
ck paper-fig3 runs/fig3a/branch.csv params.rho 0.95 0.85 0.81 0.79 0.785 0.78 0.7 0.55 > out_fig3a.txt &
ck paper-fig3 runs/fig3b/branch.csv params.rho 0.7835 0.7845 0.788 > out_fig3b.txt &
ck paper-fig3 runs/fig3c/branch.csv params.rho 1.2 0.98 0.95 > out_fig3c.txt &
ck sticking-mu0.1 runs/stick/branch.csv params.rho --rows 0 10 40 70 100 -1 > out_stick.txt &
ck paper-fig3 runs/fig3paper/branch.csv params.rho --set model.normal_force=paper 0.9 0.8 0.79 0.7 > out_paper.txt &
ck sticking-mu0.1 runs/musk/branch.csv params.rho --set params.mu_static=0.15 --set params.mu_kinetic=0.1 0.9 0.95 > out_musk.txt &
ck paper-fig3 runs/pd/branch.csv params.v --set params.rho=0.5081632653061224 0.45 0.41 0.38 > out_pd.txt &
ck paper-fig3 runs/pd2/branch.csv params.v --period 2 --set params.rho=0.5081632653061224 --rows 0 300 700 -1 > out_pd2.txt &
wait
PYTHONPATH="$here" $P "$here/zero_and_dt.py" > out_zero_dt.txt
grep -h "RESULT\|^==" out_*.txt; grep -h WORST out_*.txt
