"""Independent Floquet-multiplier check for capsim's stick-slip capsule.

Written from docs/model.md only (dimensionless equations, rigid/paper normal
force, Coulomb friction with mu_static = mu_kinetic = mu unless given).
Fixed-step RK4 with guard location by bisection on a partial RK4 step.
Section map P: z=(theta, theta', X') at tau=0 -> z at tau = n*2*pi/omega,
forcing T = h cos(omega tau).
"""
import math
import sys
import itertools
import numpy as np

L_M, G = 0.3, 9.81           # default scale (Table 1), used for SI <-> dimless
WN = math.sqrt(G / L_M)

SLIP_P, SLIP_N, STICK = 1, -1, 0


class Model:
    def __init__(self, lam, rho, v, h, omega, mu, mu_s=None, normal="rigid", dt=2e-4):
        self.lam, self.rho, self.v, self.h, self.om = lam, rho, v, h, omega
        self.mu = mu                      # kinetic
        self.mus = mu if mu_s is None else mu_s   # static
        self.paper = (normal == "paper")
        self.dt = dt
        self.T = 2 * math.pi / omega

    # ---- accelerations, derived here from eq. 5 + cart eq + normal force ----
    def acc(self, mode, tau, th, thd):
        S, C = math.sin(th), math.cos(th)
        L1 = self.lam + 1.0
        w2 = thd * thd
        e = (self.rho * th + self.v * thd) * S if self.paper else 0.0
        f1 = self.h * math.cos(self.om * tau) + S - self.rho * th - self.v * thd
        if mode == STICK:
            thdd = f1
            n = L1 - S * thdd - C * w2 - e
            D = C * thdd - S * w2           # friction needed: f = -D
            return thdd, 0.0, n, D, math.inf
        s = float(mode)
        ms = self.mu * s
        # [ 1          -C ] [thdd]   [ f1 ]
        # [ -C-ms*S    L1 ] [xdd ] = [ -S w2 - ms (L1 - C w2 - e) ]
        b2 = -S * w2 - ms * (L1 - C * w2 - e)
        a21 = -C - ms * S
        det = L1 * 1.0 - (-C) * a21
        thdd = (f1 * L1 - (-C) * b2) / det
        xdd = (1.0 * b2 - a21 * f1) / det
        n = L1 - S * thdd - C * w2 - e
        return thdd, xdd, n, 0.0, det

    def rhs(self, mode, tau, y):
        th, thd, xd = y[0], y[1], y[2]
        thdd, xdd, n, D, det = self.acc(mode, tau, th, thd)
        if mode == STICK:
            return (thd, thdd, 0.0, 0.0)
        return (thd, thdd, xdd, xd)

    def guards(self, mode, tau, y):
        thdd, xdd, n, D, det = self.acc(mode, tau, y[0], y[1])
        if mode == STICK:
            return (self.mus * n - D, self.mus * n + D, n)
        return (mode * y[2], n, det)

    def rk4(self, mode, tau, y, dt):
        f = self.rhs
        k1 = f(mode, tau, y)
        y2 = tuple(y[i] + 0.5 * dt * k1[i] for i in range(4))
        k2 = f(mode, tau + 0.5 * dt, y2)
        y3 = tuple(y[i] + 0.5 * dt * k2[i] for i in range(4))
        k3 = f(mode, tau + 0.5 * dt, y3)
        y4 = tuple(y[i] + dt * k3[i] for i in range(4))
        k4 = f(mode, tau + dt, y4)
        return tuple(y[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(4))

    def mode_at_rest(self, tau, th, thd):
        thdd, _, n, D, _ = self.acc(STICK, tau, th, thd)
        if n <= 0:
            raise RuntimeError("lift-off")
        if -self.mus * n <= D <= self.mus * n:
            return STICK
        return SLIP_P if D > 0 else SLIP_N

    def flow(self, z, nper=1, record=False):
        """Integrate from tau=0 to nper*T. Returns (z_end, X_end, modes, switch taus)."""
        tau_end = nper * self.T
        th, thd, xd = z
        if xd > 0:
            mode = SLIP_P
        elif xd < 0:
            mode = SLIP_N
        else:
            mode = self.mode_at_rest(0.0, th, thd)
        y = (th, thd, xd if mode != STICK else 0.0, 0.0)
        tau = 0.0
        modes = [mode]
        sw = []
        fresh = True  # just switched: slip guard s*X' starts at exactly 0
        while tau < tau_end - 1e-14:
            dt = min(self.dt, tau_end - tau)
            y1 = self.rk4(mode, tau, y, dt)
            g1 = self.guards(mode, tau + dt, y1)
            if min(g1) > 0:
                tau, y = tau + dt, y1
                fresh = False
                continue
            # locate the earliest guard crossing by bisection on partial steps
            best = None
            for gi in range(3):
                if g1[gi] > 0:
                    continue
                lo, hi = 0.0, dt
                for _ in range(200):
                    mid = 0.5 * (lo + hi)
                    if mid == lo or mid == hi:
                        break
                    ym = self.rk4(mode, tau, y, mid)
                    if self.guards(mode, tau + mid, ym)[gi] > 0:
                        lo = mid
                    else:
                        hi = mid
                if best is None or hi < best[0]:
                    best = (hi, gi)
            de, gi = best
            if de == 0.0 and fresh:
                raise RuntimeError("guard already violated at switch")
            if mode != STICK and gi == 1 or mode == STICK and gi == 2:
                raise RuntimeError("lift-off at tau=%g" % (tau + de))
            if mode != STICK and gi == 2:
                raise RuntimeError("Painleve det=0")
            ye = self.rk4(mode, tau, y, de)
            tau = tau + de
            if mode == STICK:
                new = SLIP_P if gi == 0 else SLIP_N
            else:
                new = self.mode_at_rest(tau, ye[0], ye[1])
            y = (ye[0], ye[1], 0.0, ye[3])
            mode = new
            modes.append(mode)
            sw.append(tau)
            fresh = True
        return np.array(y[:3]), y[3], modes, sw

    def P(self, z, nper=1):
        return self.flow(z, nper)[0]


def jac_central(m, z, nper, hstep, stick_section=False):
    dims = 2 if stick_section else 3
    J = np.zeros((dims, dims))
    for j in range(dims):
        e = np.zeros(3); e[j] = hstep
        J[:, j] = (m.P(z + e, nper)[:dims] - m.P(z - e, nper)[:dims]) / (2 * hstep)
    return J


def newton(m, z, nper, tol=1e-12, maxit=12, stick_section=False):
    for it in range(maxit):
        F = m.P(z, nper) - z
        if stick_section:
            F[2] = 0.0
        r = np.max(np.abs(F))
        if r < tol:
            return z, r, it
        J = jac_central(m, z, nper, 1e-6, stick_section)
        d = J.shape[0]
        dz = np.linalg.solve(J - np.eye(d), -F[:d])
        z = z.copy(); z[:d] += dz
    F = m.P(z, nper) - z
    return z, np.max(np.abs(F[: (2 if stick_section else 3)])), maxit


def sort_mod(ev):
    ev = np.asarray(ev, dtype=complex)
    return ev[np.lexsort((-ev.imag, -np.abs(ev)))]


def match_diff(a, b):
    a = np.asarray(a, complex); b = np.asarray(b, complex)
    return min(max(abs(a[i] - b[p[i]]) for i in range(3)) for p in itertools.permutations(range(3)))
