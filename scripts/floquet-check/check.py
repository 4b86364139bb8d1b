"""Usage: python check.py SCENE BRANCH_CSV PARAM VALUE [VALUE...] [--period N] [--set key=val ...] [--dt DT]
Picks the branch.csv row nearest to each VALUE, refines the fixed point with Newton on
our own map, and compares central-FD multipliers with capsim's mult1..3."""
import sys, csv, math, tomllib, argparse, pathlib
import numpy as np
from floq import Model, jac_central, newton, sort_mod, match_diff, WN, L_M, STICK

ap = argparse.ArgumentParser()
ap.add_argument("scene"); ap.add_argument("branch"); ap.add_argument("param")
ap.add_argument("values", nargs="+", type=float)
ap.add_argument("--period", type=int, default=1)
ap.add_argument("--set", action="append", default=[])
ap.add_argument("--rows", action="store_true", help="VALUEs are row indices (0-based; negative from end)")
ap.add_argument("--dt", type=float, default=2e-4)
ap.add_argument("--steps", default="1e-5,1e-6,1e-7")
a = ap.parse_args()

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"
sc = tomllib.load(open(SCENES / f"{a.scene}.toml", "rb"))
p = dict(sc["params"]); normal = sc.get("model", {}).get("normal_force", "rigid")
for kv in a.set:
    k, v = kv.split("=")
    sec, key = k.split(".")
    if sec == "params": p[key] = float(v)
    elif sec == "model" and key == "normal_force": normal = v
rows = list(csv.DictReader(open(a.branch)))
key = a.param.split(".")[1]
np.set_printoptions(precision=8, suppress=True, linewidth=150)
worst = 0
for val in a.values:
    r = rows[int(val)] if a.rows else min(rows, key=lambda r: abs(float(r["value"]) - val))
    pv = float(r["value"]); q = dict(p); q[key] = pv
    m = Model(q["lambda"], q["rho"], q["v"], q["h"], q["omega"], q["mu"], q.get("mu_static"),
              normal, dt=a.dt)
    z0 = np.array([float(r["theta_rad"]), float(r["theta_dot_rad_s"]) / WN,
                   float(r["x_dot_m_s"]) / (L_M * WN)])
    stick_sec = (z0[2] == 0.0)
    res0 = np.max(np.abs(m.P(z0, a.period) - z0))
    z, res, it = newton(m, z0, a.period, stick_section=stick_sec)
    zend, X, modes, sw = m.flow(z, a.period)
    names = {1: "slip+", -1: "slip-", 0: "stick"}
    capm = sort_mod([complex(float(r[f"mult{i}_re"]), float(r[f"mult{i}_im"])) for i in (1, 2, 3)])
    print(f"== {a.scene} {a.param}={pv!r} period {a.period} ({normal}); capsim stick_phases={r['stick_phases_per_period']} stable={r['stable']}")
    print(f"   capsim z0 residual |P(z0)-z0| = {res0:.2e}; Newton: |dz| = {np.max(np.abs(z-z0)):.2e}, residual {res:.1e} after {it} it")
    print(f"   modes: {' '.join(names[x] for x in modes)}; avg vel {X/(a.period*m.T)*L_M*WN:.6e} m/s (capsim {float(r['avg_velocity_m_s']):.6e})")
    print(f"   capsim : {capm}")
    evs = []
    for hs in [float(s) for s in a.steps.split(",")]:
        J = jac_central(m, z, a.period, hs, stick_sec)
        ev = np.linalg.eigvals(J)
        if stick_sec: ev = np.append(ev, 0.0)
        ev = sort_mod(ev); evs.append(ev)
        print(f"   h={hs:.0e}: {ev}  maxdiff vs capsim {match_diff(ev, capm):.2e}")
    d = match_diff(evs[1], capm); worst = max(worst, d)
    spread = max(match_diff(e, evs[1]) for e in evs)
    print(f"   RESULT max|diff| (h=1e-6) = {d:.2e}; spread over h = {spread:.1e}")
print("WORST", worst)
