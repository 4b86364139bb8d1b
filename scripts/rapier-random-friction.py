"""Random friction cases, rapier against the ODE: final X relative error.

    python scripts/rapier-random-friction.py [--seeds 1-8] [--cases 30] [--set engine.KEY=VALUE]

Needs the Python package (`pip install ./python`). Each case is
`sticking-mu0.1` with random lambda, rho, v, h, omega, a random friction law
(static/kinetic, anisotropic or one mu), a random start angle and 20, 30 or
50 periods, cross-checked as `capsim validate` does (the same metrics, at
matched instants). Prints the worst cases of each seed (final_x_rel, max
|dtheta|, the command that reruns it) and how many exceed the issue's 2e-3.
Found the suite cases `stops-through-zero-sk` and `many-starts-sk`. A sweep,
not a test: run it after changing the rigid engine's friction logic.
"""

from __future__ import annotations

import argparse
import math
import random

import capsim


def case(rng: random.Random) -> tuple[str, list[str]]:
    sets = [
        f"params.lambda={rng.choice([1.8, 3.6, 6.0])}",
        f"params.rho={rng.uniform(0.5, 2.0)}",
        f"params.v={rng.uniform(0.2, 1.5)}",
        f"params.h={rng.uniform(0.5, 1.5)}",
        f"params.omega={rng.uniform(1.0, 2.5)}",
        f"run.duration_periods={rng.choice([20, 30, 50])}",
    ]
    kind = rng.choice(["sk", "aniso", "mu"])
    if kind == "sk":
        mk = rng.uniform(0.02, 0.15)
        sets += [f"params.mu_static={mk * rng.uniform(1.0, 1.6)}", f"params.mu_kinetic={mk}"]
    elif kind == "aniso":
        sets += [f"params.mu_forward={rng.uniform(0.02, 0.12)}",
                 f"params.mu_backward={rng.uniform(0.02, 0.12)}"]
    else:
        sets += [f"params.mu={rng.uniform(0.01, 0.2)}"]
    sets.append(f"initial.theta_rad={rng.choice([math.pi / 3, -math.pi / 3, 0.5, -0.8])}")
    return kind, sets


def seeds(text: str) -> list[int]:
    a, _, b = text.partition("-")
    return list(range(int(a), int(b or a) + 1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1-8")
    ap.add_argument("--cases", type=int, default=30)
    ap.add_argument("--limit", type=float, default=2e-3)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="an override added to every case, e.g. engine.solver_iterations=2")
    a = ap.parse_args()
    total = over = 0
    for seed in seeds(a.seeds):
        rng = random.Random(seed)
        rows = []
        for _ in range(a.cases):
            kind, sets = case(rng)
            try:
                m = capsim.validate("sticking-mu0.1", set=sets + a.set)
            except capsim.SimulationError:
                continue  # lift-off: no final X to compare
            if "liftoff" in (m["ode_rigid"]["status"], m["rapier"]["status"]):
                continue  # the model does not hold past lift-off
            v = m["vs_rigid"]
            rows.append((v["final_x_rel"], v["max_theta_rad"], kind, sets))
        rows.sort(key=lambda w: -w[0])
        n_over = sum(w[0] > a.limit for w in rows)
        total, over = total + len(rows), over + n_over
        print(f"seed {seed}: {len(rows)} cases, {n_over} over {a.limit:g}")
        for rel, th, kind, sets in rows[:2]:
            print(f"  final_x_rel {rel:.2e}, max |dtheta| {th:.1e} rad, {kind}: "
                  "capsim validate sticking-mu0.1 --set " + " --set ".join(sets))
    print(f"all: {total} cases, {over} over {a.limit:g}")


if __name__ == "__main__":
    main()
