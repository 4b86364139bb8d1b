"""The paper's Fig. 3 from Python: the bifurcation diagram of the pendulum
angle on the Poincaré section against the stiffness rho, and the capsule's
average velocity against rho (scene paper-fig3: h = 1.5, v = 0.8, rho over
[0, 5.1]).

    pip install ./python matplotlib
    python examples/fig3_bifurcation.py [--steps 511] [--out fig3_bifurcation.png]

Each rho value is one Poincaré section (100 forcing periods dropped, 50
recorded; the CLI's `capsim sweep paper-fig3` computes the same numbers).
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import capsim  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description="The paper's Fig. 3 (bifurcation in rho) with matplotlib")
    ap.add_argument("--steps", type=int, default=None, help="rho values (default: the scene's 511)")
    ap.add_argument("--threads", type=int, default=0, help="worker threads (0 = all cores)")
    ap.add_argument("--out", default="fig3_bifurcation.png")
    a = ap.parse_args()

    sw = capsim.sweep("paper-fig3", steps=a.steps, threads=a.threads)
    t, pc = sw.table, sw.poincare
    ok = np.array(t["outcome"]) == "ok"
    print(f"{len(sw)} rho values, {ok.sum()} ok, {len(pc['k'])} section points")

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    ax1.plot(pc["value"], pc["theta_rad"], ".", color="k", ms=1.5)
    ax1.set_ylabel(r"$\theta$ on the section [rad]")
    ax1.set_title("paper-fig3: Poincaré section at the forcing phase (h = 1.5, v = 0.8)")
    ax2.plot(t["value"][ok], t["avg_velocity_m_s"][ok] * 1e3, "-", color="tab:blue", lw=1)
    ax2.axhline(0.0, color="0.6", lw=0.5)
    ax2.set_xlabel(r"$\rho$ (dimensionless stiffness)")
    ax2.set_ylabel("average velocity [mm/s]")
    best = int(np.argmax(np.where(ok, t["avg_velocity_m_s"], -np.inf)))
    ax2.plot(t["value"][best], t["avg_velocity_m_s"][best] * 1e3, "o", color="tab:red",
             label=f"fastest: rho = {t['value'][best]:.2f}, {t['avg_velocity_m_s'][best] * 1e3:.2f} mm/s")
    ax2.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
