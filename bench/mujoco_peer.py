#!/usr/bin/env python3
"""Peer benchmark (issue 12 section 2): the capsule robot of paper-fig6-rho0.9
in MuJoCo beside `capsim bench rapier`, measured in the same run, with the
accuracy of both against capsim's ODE (max |dtheta| over 10 s, |dx(10 s)|).

Optional dependency, not part of the tests:

    python3 -m venv target/peer-venv
    target/peer-venv/bin/pip install mujoco numpy
    cargo build --release
    target/peer-venv/bin/python bench/mujoco_peer.py [--repeats 7] [--dt 1e-4]

The MuJoCo model: a box cart on a plane with x and z slide joints (friction
mu), the pendulum on a hinge with stiffness k and damping c (springref 0), the
point mass m as an explicit inertial at distance l, a motor with
ctrl = A cos(Omega t); Euler integrator, rolled out with `mujoco.rollout`
(1 thread). All speeds are medians over the repeats.
"""

import argparse
import csv
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import mujoco
import numpy as np
from mujoco import rollout

# paper-fig6-rho0.9 in SI (src/model/params.rs: Table 1 scale, eqs. 2-4).
M_SMALL, L, G = 0.138, 0.3, 9.81
LAMBDA, RHO, V, H, OMEGA, MU = 3.6, 0.9, 0.8, 1.0, 1.7, 0.01
OMEGA_N = math.sqrt(G / L)
MGL = M_SMALL * G * L
BIG_M = LAMBDA * M_SMALL
K = RHO * MGL
C = V * MGL / OMEGA_N
A = H * MGL
OMEGA_RAD_S = OMEGA * OMEGA_N
THETA0 = math.pi / 3
DURATION_S = 10.0
HALF = 0.02  # half height of the cart box, m

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CAPSIM = os.path.join(ROOT, "target", "release", "capsim")


def mjcf(dt):
    """The robot: theta is measured from the upward vertical, positive when the
    ball moves to -x (capsim's convention), hence the hinge axis -y."""
    return f"""
<mujoco model="capsule-robot">
  <option timestep="{dt}" integrator="Euler" gravity="0 0 {-G}" cone="pyramidal"/>
  <worldbody>
    <geom name="floor" type="plane" size="100 1 0.1" friction="{MU} 0 0"
          solref="{max(2 * dt, 5e-4)} 1"/>
    <body name="cart" pos="0 0 {HALF}">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <geom name="box" type="box" size="0.05 0.05 {HALF}" mass="{BIG_M}"
            friction="{MU} 0 0" condim="3" solref="{max(2 * dt, 5e-4)} 1"/>
      <body name="pendulum" pos="0 0 {HALF}">
        <joint name="hinge" type="hinge" axis="0 -1 0" stiffness="{K}"
               springref="0" damping="{C}"/>
        <inertial pos="0 0 {L}" mass="{M_SMALL}" diaginertia="1e-9 1e-9 1e-9"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="drive" joint="hinge" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
"""


def ode_reference(tmp, sets):
    """capsim's ODE and rapier traces over 10 s: (t, theta, x) every 0.01 s
    (`sets` are the rapier engine's overrides)."""
    out = os.path.join(tmp, "ref")
    args = [CAPSIM, "run", "paper-fig6-rho0.9", "--engine", "both", "-q",
            "--set", f"run.duration_s={DURATION_S}", "--out", out]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)

    def load(engine):
        with open(os.path.join(out, engine, "trace.csv")) as f:
            rows = list(csv.DictReader(f))
        return np.array([[float(r["t_s"]), float(r["theta_rad"]), float(r["x_m"])] for r in rows])

    return load("ode"), load("rapier")


def errors(ref, t, theta, x):
    """max |dtheta| on the reference's instants and |dx| at the end."""
    th = np.interp(ref[:, 0], t, theta)
    xx = np.interp(ref[:, 0], t, x)
    return float(np.max(np.abs(th - ref[:, 1]))), float(abs(xx[-1] - ref[-1, 2]))


def mujoco_run(dt, repeats):
    model = mujoco.MjModel.from_xml_string(mjcf(dt))
    data = mujoco.MjData(model)
    data.qpos[:] = [0.0, 0.0, THETA0]
    mujoco.mj_forward(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state0, spec)
    nstep = int(round(DURATION_S / dt))
    # ctrl of step i acts over [t_i, t_i + dt].
    t_ctrl = np.arange(nstep) * dt
    control = (A * np.cos(OMEGA_RAD_S * t_ctrl)).reshape(1, nstep, 1)
    times = []
    states = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        states, _ = rollout.rollout(model, data, state0, control)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    s = states[0]
    t = s[:, 0]
    x, theta = s[:, 1], s[:, 3]
    return nstep / med, med, np.concatenate([[0.0], t]), np.concatenate([[THETA0], theta]), np.concatenate([[0.0], x])


def capsim_bench(repeats, sets):
    args = [CAPSIM, "bench", "rapier", "--repeats", str(repeats)]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    m = re.search(r"([0-9]+) steps/s", out)
    return float(m.group(1)), out.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--dt", type=float, default=1e-4)
    ap.add_argument("--set", action="append", default=[], help="capsim engine overrides")
    a = ap.parse_args()
    if not os.path.exists(CAPSIM):
        sys.exit(f"{CAPSIM} not found: run `cargo build --release` first")
    sets = list(a.set)
    if a.dt != 1e-4:
        sets.append(f"engine.dt_s={a.dt}")
    with tempfile.TemporaryDirectory() as tmp:
        ode, rap = ode_reference(tmp, sets)
    mj_sps, mj_med, t, theta, x = mujoco_run(a.dt, a.repeats)
    cap_sps, cap_text = capsim_bench(a.repeats, sets)
    mj_th, mj_x = errors(ode, t, theta, x)
    rp_th, rp_x = errors(ode, rap[:, 0], rap[:, 1], rap[:, 2])
    print(f"paper-fig6-rho0.9, 10 s at dt = {a.dt:g} s, medians of {a.repeats}")
    print(f"mujoco {mujoco.__version__} Euler rollout (1 thread): {mj_sps:,.0f} steps/s "
          f"({mj_med:.3f} s); max|dtheta| {mj_th:.2e} rad, |dx(10 s)| {mj_x:.2e} m")
    print(f"capsim rapier (defaults{' + ' + ' '.join(sets) if sets else ''}): {cap_sps:,.0f} steps/s; "
          f"max|dtheta| {rp_th:.2e} rad, |dx(10 s)| {rp_x:.2e} m  (ODE reference, sampled every 0.01 s)")
    print(f"speed ratio capsim / mujoco: {cap_sps / mj_sps:.2f}")
    print(cap_text)


if __name__ == "__main__":
    main()
