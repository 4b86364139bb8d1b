/* Independent reference solver for the capsim stick-slip capsule model.
 * Written from docs/model.md and docs/continuation.md only (no capsim code).
 * paper-fig3's parameters (scenes/paper-fig3.toml) are the defaults in main().
 *
 * State y = (theta, theta', X, X')  (dimensionless, primes d/dtau).
 * Modes: +1 slip+, -1 slip-, 0 stick.
 * Integrator: classical RK4 on a fixed grid of N steps per forcing period,
 * guards located by root finding (Illinois + bisection) on the step length
 * of a single RK4 step from the last grid point (so the event is a smooth
 * function of the initial data to rounding).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <complex.h>

typedef struct {
    double lam, rho, v, h, om, mu;
    int paper;      /* 0 rigid, 1 paper */
    int N;          /* RK4 steps per period */
} Par;

/* ------------------------------------------------------------------ */
/* event log for one map evaluation */
#define MAXEV 256
typedef struct {
    int n;
    double tau[MAXEV];
    int from[MAXEV], to[MAXEV];   /* modes */
    double q[MAXEV];              /* at X'=0 crossings: |D| - mu n_stick (>0 reversal, <0 stick) */
    double minslipabs;            /* min over slip of |X'| away from switches (grid samples) */
    double sticktime;             /* total stick time */
    double minn;                  /* min normal force */
} Log;

static int verbose = 0;

static double e_term(const Par *p, double th, double thd) {
    return p->paper ? (p->rho * th + p->v * thd) * sin(th) : 0.0;
}

/* stick quantities: theta'' (stick), D, n */
static void stickq(const Par *p, double tau, const double *y, double *th2, double *D, double *n) {
    double th = y[0], thd = y[1];
    double s = sin(th), c = cos(th);
    double T = p->h * cos(p->om * tau);
    double f1 = T + s - p->rho * th - p->v * thd;
    *th2 = f1;
    *D = c * f1 - s * thd * thd;
    *n = (p->lam + 1) - s * f1 - c * thd * thd - e_term(p, th, thd);
}

static int fatal_err = 0;

static void rhs(const Par *p, double tau, const double *y, int mode, double *dy) {
    double th = y[0], thd = y[1];
    double s = sin(th), c = cos(th);
    double T = p->h * cos(p->om * tau);
    double f1 = T + s - p->rho * th - p->v * thd;
    dy[0] = thd;
    dy[2] = y[3];
    if (mode == 0) {
        dy[1] = f1;
        dy[3] = 0.0;
        dy[2] = 0.0;
        return;
    }
    double sg = (double)mode, mu = p->mu, L1 = p->lam + 1;
    double e = e_term(p, th, thd);
    double a = c + mu * sg * s;
    double f2 = -s * thd * thd + mu * sg * c * thd * thd - mu * sg * (L1 - e);
    double Del = L1 - c * a;
    if (Del <= 0) fatal_err = 1;
    dy[1] = (L1 * f1 + c * f2) / Del;
    dy[3] = (a * f1 + f2) / Del;
}

static double normal_force(const Par *p, double tau, const double *y, int mode) {
    double dy[4];
    rhs(p, tau, y, mode, dy);
    double th = y[0], thd = y[1];
    return (p->lam + 1) - sin(th) * dy[1] - cos(th) * thd * thd - e_term(p, th, thd);
}

static void rk4(const Par *p, double tau, const double *y, int mode, double h, double *out) {
    double k1[4], k2[4], k3[4], k4[4], yt[4];
    int i;
    rhs(p, tau, y, mode, k1);
    for (i = 0; i < 4; i++) yt[i] = y[i] + 0.5 * h * k1[i];
    rhs(p, tau + 0.5 * h, yt, mode, k2);
    for (i = 0; i < 4; i++) yt[i] = y[i] + 0.5 * h * k2[i];
    rhs(p, tau + 0.5 * h, yt, mode, k3);
    for (i = 0; i < 4; i++) yt[i] = y[i] + h * k3[i];
    rhs(p, tau + h, yt, mode, k4);
    for (i = 0; i < 4; i++) out[i] = y[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    if (mode == 0) out[3] = 0.0, out[2] = y[2];
}

/* guard values for mode at (tau,y): returns number of guards, g[] */
static int guards(const Par *p, double tau, const double *y, int mode, double *g) {
    if (mode != 0) {
        g[0] = mode * y[3];
        return 1;
    }
    double th2, D, n;
    stickq(p, tau, y, &th2, &D, &n);
    g[0] = p->mu * n - D;   /* -> slip+ */
    g[1] = p->mu * n + D;   /* -> slip- */
    return 2;
}

/* g_k(rk4 step of length hh) */
static double gstep(const Par *p, double tau, const double *y, int mode, double hh, int k) {
    double y1[4], g[2];
    rk4(p, tau, y, mode, hh, y1);
    guards(p, tau + hh, y1, mode, g);
    return g[k];
}

/* find root of g_k on (a,b] with ga>0, gb<0; Illinois */
static double findroot(const Par *p, double tau, const double *y, int mode, int k, double a, double ga, double b, double gb) {
    int side = 0, it;
    for (it = 0; it < 200; it++) {
        double c = (a * gb - b * ga) / (gb - ga);
        if (!(c > a && c < b)) c = 0.5 * (a + b);
        if (b - a < 1e-16 * (1 + fabs(tau))) break;
        double gc = gstep(p, tau, y, mode, c, k);
        if (gc == 0) return c;
        if (gc < 0) { b = c; gb = gc; if (side == -1) ga *= 0.5; side = -1; }
        else        { a = c; ga = gc; if (side == 1) gb *= 0.5; side = 1; }
        if (b - a < 1e-16) break;
    }
    return b;  /* the point on the violated side (g<=0) */
}

/* initial mode for state y at tau */
static int start_mode(const Par *p, double tau, const double *y) {
    if (y[3] > 0) return 1;
    if (y[3] < 0) return -1;
    double th2, D, n;
    stickq(p, tau, y, &th2, &D, &n);
    if (D > p->mu * n) return 1;
    if (D < -p->mu * n) return -1;
    return 0;
}

/* integrate from tau0 over nper periods; y updated, mode updated */
static int integrate(const Par *p, double tau0, double span_periods, double *y, int *mode, Log *lg) {
    double Tp = 2 * M_PI / p->om;
    long Nst = (long) llround(p->N * span_periods);
    double H = Tp * span_periods / Nst;
    double tau = tau0;
    long k;
    if (lg) { lg->n = 0; lg->minslipabs = 1e300; lg->sticktime = 0; lg->minn = 1e300; }
    for (k = 0; k < Nst; k++) {
        double tt = tau0 + (k + 1) * H;
        int guardcount = 0;
        while (tau < tt) {
            double hh = tt - tau, y1[4], g0[2], g1[2];
            int ng = guards(p, tau, y, *mode, g0);
            rk4(p, tau, y, *mode, hh, y1);
            guards(p, tt, y1, *mode, g1);
            double best = 2 * hh; int bk = -1;
            for (int j = 0; j < ng; j++) {
                if (g1[j] < 0) {
                    double a = 0, ga = g0[j];
                    if (!(ga > 0)) {
                        /* guard starts at 0 (just switched): find a positive point */
                        int ok = 0;
                        for (double fr = 1e-3; fr < 1; fr *= 2) {
                            double gg = gstep(p, tau, y, *mode, fr * hh, j);
                            if (gg > 0) { a = fr * hh; ga = gg; ok = 1; break; }
                        }
                        if (!ok) {
                            if (ga == 0) { /* treat as immediate switch */ a = -1; }
                            else { fprintf(stderr, "guard negative at start (mode %d, g=%g) tau=%g\n", *mode, ga, tau); return -1; }
                        }
                    }
                    double r = (a < 0) ? 0.0 : findroot(p, tau, y, *mode, j, a, ga, hh, g1[j]);
                    if (r < best) { best = r; bk = j; }
                }
            }
            if (bk < 0) {
                if (*mode == 0 && lg) lg->sticktime += hh;
                memcpy(y, y1, sizeof y1);
                tau = tt;
                if (*mode != 0 && lg && fabs(y[3]) < lg->minslipabs) lg->minslipabs = fabs(y[3]);
                if (lg) { double nn = normal_force(p, tau, y, *mode); if (nn < lg->minn) lg->minn = nn; }
                if (normal_force(p, tau, y, *mode) <= 0) { fprintf(stderr, "lift-off\n"); return -2; }
                continue;
            }
            /* event */
            if (++guardcount > 50) { fprintf(stderr, "too many events in a step\n"); return -3; }
            double ye[4];
            if (best > 0) rk4(p, tau, y, *mode, best, ye); else memcpy(ye, y, sizeof ye);
            if (*mode == 0 && lg) lg->sticktime += best;
            tau += best;
            int old = *mode, nw;
            double q = 0;
            if (old != 0) {
                ye[3] = 0.0;
                double th2, D, n;
                stickq(p, tau, ye, &th2, &D, &n);
                q = fabs(D) - p->mu * n;
                if (D > p->mu * n) nw = 1;
                else if (D < -p->mu * n) nw = -1;
                else nw = 0;
            } else {
                nw = (bk == 0) ? 1 : -1;
                ye[3] = 0.0;
            }
            if (lg && lg->n < MAXEV) {
                lg->tau[lg->n] = tau; lg->from[lg->n] = old; lg->to[lg->n] = nw; lg->q[lg->n] = q; lg->n++;
            }
            if (verbose) fprintf(stderr, "event tau=%.15f %d->%d q=%.3e\n", tau, old, nw, q);
            memcpy(y, ye, sizeof ye);
            *mode = nw;
            if (tau >= tt) tau = tt;
        }
    }
    if (fatal_err) { fprintf(stderr, "Delta<=0\n"); return -4; }
    return 0;
}

/* stroboscopic map over nper periods (or half period with reflection if half=1). z=(th,thd,Xd) */
static int pmap(const Par *p, const double *z, double nper, int half, double *out, double *dX, Log *lg) {
    double y[4] = {z[0], z[1], 0.0, z[2]};
    int mode = start_mode(p, 0.0, y);
    int r = integrate(p, 0.0, half ? 0.5 : nper, y, &mode, lg);
    if (half) { out[0] = -y[0]; out[1] = -y[1]; out[2] = -y[3]; if (dX) *dX = -y[2]; }
    else { out[0] = y[0]; out[1] = y[1]; out[2] = y[3]; if (dX) *dX = y[2]; }
    return r;
}

static double det3(double A[3][3]) {
    return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1])
         - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
         + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

static int solve3(double A[3][3], double *b, double *x) {
    double d = det3(A);
    if (d == 0) return -1;
    for (int c = 0; c < 3; c++) {
        double B[3][3];
        memcpy(B, A, sizeof B);
        for (int r = 0; r < 3; r++) B[r][c] = b[r];
        x[c] = det3(B) / d;
    }
    return 0;
}

/* central-difference Jacobian of the map; with RICH=1 Richardson-extrapolated
   from steps del and del/2 (removes the O(del^2) truncation term) */
static int RICH = 0;
static int jac1(const Par *p, const double *z, double nper, int half, double del, double J[3][3]);
static int jac(const Par *p, const double *z, double nper, int half, double del, double J[3][3]) {
    if (!RICH) return jac1(p, z, nper, half, del, J);
    double J1[3][3], J2[3][3];
    if (jac1(p, z, nper, half, del, J1)) return -1;
    if (jac1(p, z, nper, half, del / 2, J2)) return -1;
    for (int r = 0; r < 3; r++) for (int c = 0; c < 3; c++) J[r][c] = (4 * J2[r][c] - J1[r][c]) / 3;
    return 0;
}
static int jac1(const Par *p, const double *z, double nper, int half, double del, double J[3][3]) {
    for (int c = 0; c < 3; c++) {
        double zp[3], zm[3], fp[3], fm[3];
        memcpy(zp, z, sizeof zp); memcpy(zm, z, sizeof zm);
        zp[c] += del; zm[c] -= del;
        if (pmap(p, zp, nper, half, fp, NULL, NULL)) return -1;
        if (pmap(p, zm, nper, half, fm, NULL, NULL)) return -1;
        for (int r = 0; r < 3; r++) J[r][c] = (fp[r] - fm[r]) / (2 * del);
    }
    return 0;
}

/* eigenvalues of 3x3 via characteristic polynomial and Newton-polished real root */
static void eig3(double J[3][3], double complex ev[3]) {
    double tr = J[0][0] + J[1][1] + J[2][2];
    double m2 = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) + (J[0][0] * J[2][2] - J[0][2] * J[2][0]) + (J[1][1] * J[2][2] - J[1][2] * J[2][1]);
    double dt = det3(J);
    /* p(x) = x^3 - tr x^2 + m2 x - dt */
    double bnd = 1 + fabs(tr) + fabs(m2) + fabs(dt);
    double a = -bnd, b = bnd;
    for (int i = 0; i < 200; i++) {
        double c = 0.5 * (a + b);
        double pc = ((c - tr) * c + m2) * c - dt;
        if (pc > 0) b = c; else a = c;
    }
    double r = 0.5 * (a + b);
    for (int i = 0; i < 5; i++) {
        double pr = ((r - tr) * r + m2) * r - dt, dp = (3 * r - 2 * tr) * r + m2;
        if (dp != 0) r -= pr / dp;
    }
    /* deflate: x^3 - tr x^2 + m2 x - dt = (x - r)(x^2 + B x + C) */
    double B = r - tr, C = (fabs(r) > 1e-8) ? dt / r : m2 + r * B;
    double disc = B * B - 4 * C;
    ev[0] = r;
    if (disc >= 0) {
        double sq = sqrt(disc);
        double q = -0.5 * (B + (B >= 0 ? sq : -sq));
        ev[1] = q;
        ev[2] = (q != 0) ? C / q : 0;
    } else {
        ev[1] = -B / 2 + I * sqrt(-disc) / 2;
        ev[2] = -B / 2 - I * sqrt(-disc) / 2;
    }
}

/* Newton for fixed point of map (P^nper or G). returns 0 on success. */
static int newton(const Par *p, double *z, double nper, int half, double del, int maxit, double tol, int quiet) {
    for (int it = 0; it < maxit; it++) {
        double f[3], J[3][3], b[3], dz[3];
        if (pmap(p, z, nper, half, f, NULL, NULL)) return -1;
        for (int i = 0; i < 3; i++) b[i] = -(f[i] - z[i]);
        double res = fabs(b[0]) + fabs(b[1]) + fabs(b[2]);
        if (!quiet) fprintf(stderr, "  newton it %d res %.3e\n", it, res);
        if (res < tol) return 0;
        if (jac(p, z, nper, half, del, J)) return -1;
        for (int i = 0; i < 3; i++) J[i][i] -= 1;
        if (solve3(J, b, dz)) return -2;
        /* keep X' sign change damped */
        double lam = 1;
        for (int i = 0; i < 3; i++) z[i] += lam * dz[i];
    }
    double f[3];
    pmap(p, z, nper, half, f, NULL, NULL);
    double res = fabs(f[0] - z[0]) + fabs(f[1] - z[1]) + fabs(f[2] - z[2]);
    return res < 100 * tol ? 0 : -3;
}

/* ------------------------------------------------------------------ */
static void setpar(Par *p, const char *kv) {
    char k[64]; double val;
    if (sscanf(kv, "%63[^=]=%lf", k, &val) != 2) { fprintf(stderr, "bad arg %s\n", kv); exit(1); }
    if (!strcmp(k, "lam")) p->lam = val;
    else if (!strcmp(k, "rho")) p->rho = val;
    else if (!strcmp(k, "v")) p->v = val;
    else if (!strcmp(k, "h")) p->h = val;
    else if (!strcmp(k, "om")) p->om = val;
    else if (!strcmp(k, "mu")) p->mu = val;
    else if (!strcmp(k, "paper")) p->paper = (int)val;
    else if (!strcmp(k, "N")) p->N = (int)val;
    else { fprintf(stderr, "unknown %s\n", k); exit(1); }
}

static const char *mname(int m) { return m == 1 ? "slip+" : (m == -1 ? "slip-" : "stick"); }

static void report(const Par *p, const double *z, double nper, int half, double del) {
    double f[3], dX, J[3][3];
    Log lg;
    pmap(p, z, nper, 0, f, &dX, &lg);
    printf("z = %.15e %.15e %.15e\n", z[0], z[1], z[2]);
    printf("residual(P^n) = %.3e %.3e %.3e   dX = %.15e  mean vel = %.15e (l*omega_n)\n",
           f[0] - z[0], f[1] - z[1], f[2] - z[2], dX, dX / (nper * 2 * M_PI / p->om));
    printf("modes: %s", mname(start_mode(p, 0, (double[]){z[0], z[1], 0, z[2]})));
    for (int i = 0; i < lg.n; i++) printf(" -> %s", mname(lg.to[i]));
    printf("\n");
    for (int i = 0; i < lg.n; i++) printf("  ev tau=%.12f %s->%s q=%.6e\n", lg.tau[i], mname(lg.from[i]), mname(lg.to[i]), lg.q[i]);
    printf("stick time %.6e, min |X'| in slip (grid) %.3e, min n %.6f\n", lg.sticktime, lg.minslipabs, lg.minn);
    jac(p, z, nper, 0, del, J);
    double complex ev[3];
    eig3(J, ev);
    printf("multipliers P^%g: ", nper);
    for (int i = 0; i < 3; i++) printf(" %.9f%+.9fi", creal(ev[i]), cimag(ev[i]));
    double A[3][3], B[3][3];
    memcpy(A, J, sizeof A); memcpy(B, J, sizeof B);
    for (int i = 0; i < 3; i++) A[i][i] -= 1, B[i][i] += 1;
    printf("\n det(J-I)=%.6e det(J+I)=%.6e\n", det3(A), det3(B));
    if (half) {
        jac(p, z, 1, 1, del, J);
        eig3(J, ev);
        printf("multipliers G (half map): ");
        for (int i = 0; i < 3; i++) printf(" %.9f%+.9fi", creal(ev[i]), cimag(ev[i]));
        memcpy(A, J, sizeof A); memcpy(B, J, sizeof B);
        for (int i = 0; i < 3; i++) A[i][i] -= 1, B[i][i] += 1;
        printf("\n det(G'-I)=%.6e det(G'+I)=%.6e\n", det3(A), det3(B));
    }
}

/* values used by the root finders */
static double DEL = 1e-6;
/* test functions; *z is updated (continuation by reuse) */
static int tf_kind;  /* 1: min q among X'=0 crossings matching target index ; 2: det(J-I) of P at sym orbit (via G fixed point); 3: det(G'+I); 4: det(P'+I) ; 5: stick time*/
static int tf_evidx = -1;
static double testfun(Par *p, double *z, double nper, int *ok) {
    int half = (tf_kind == 2 || tf_kind == 3);
    *ok = 1;
    if (newton(p, z, nper, half, DEL, 30, 1e-13, 1)) { *ok = 0; return 0; }
    if (tf_kind == 7) {  /* period-2 orbit: theta(P(z)) - theta(z), the split of the doubled orbit */
        double f[3];
        pmap(p, z, 1, 0, f, NULL, NULL);
        return f[0] - z[0];
    }
    if (tf_kind == 6) {
        double f[3], dX;
        pmap(p, z, nper, 0, f, &dX, NULL);
        return dX;
    }
    if (tf_kind == 1 || tf_kind == 5) {
        double f[3]; Log lg;
        pmap(p, z, nper, 0, f, NULL, &lg);
        if (tf_kind == 5) return lg.sticktime;
        /* q of the X'=0 crossing number tf_evidx counted among the X'=0 crossings from slip */
        int c = 0;
        for (int i = 0; i < lg.n; i++) if (lg.from[i] != 0) { if (c == tf_evidx) return lg.q[i]; c++; }
        *ok = 0; return 0;
    }
    double J[3][3];
    if (tf_kind == 2) jac(p, z, nper, 0, DEL, J);
    else if (tf_kind == 3) jac(p, z, 1, 1, DEL, J);
    else jac(p, z, nper, 0, DEL, J);
    double s = (tf_kind == 2) ? -1 : 1;
    for (int i = 0; i < 3; i++) J[i][i] += s;
    return det3(J);
}

int main(int argc, char **argv) {
    Par p = {3.6, 0.9, 0.8, 1.5, 1.7, 0.01, 0, 4000};
    if (argc < 2) {
        fprintf(stderr, "usage: caps CMD [key=val ...]\n"
            " sim      th0 thd0 xd0 nper           : transient, print section points\n"
            " orbit    th thd xd nper half         : Newton, report\n"
            " root     th thd xd nper kind idx pname a b : secant/bisection in parameter on test function\n"
            " scan     th thd xd nper kind idx pname a b steps : tabulate test function\n");
        return 1;
    }
    const char *cmd = argv[1];
    int ai = 2;
    double args[16]; int na = 0;
    const char *pname = NULL;
    for (; ai < argc; ai++) {
        if (strchr(argv[ai], '=')) setpar(&p, argv[ai]);
        else if (!strcmp(argv[ai], "-v")) verbose = 1;
        else if (!strcmp(argv[ai], "rho") || !strcmp(argv[ai], "v")) pname = argv[ai];
        else if (!strncmp(argv[ai], "del", 3)) DEL = atof(argv[ai] + 3);
        else if (!strcmp(argv[ai], "rich")) RICH = 1;
        else args[na++] = atof(argv[ai]);
    }
    if (!strcmp(cmd, "sim")) {
        double y[4] = {args[0], args[1], 0, args[2]};
        int mode = start_mode(&p, 0, y);
        int nper = (int)args[3];
        double Tp = 2 * M_PI / p.om;
        for (int k = 0; k < nper; k++) {
            Log lg;
            double X0 = y[2];
            if (integrate(&p, k * Tp, 1, y, &mode, &lg)) return 1;
            if (k >= nper - 6) printf("%d %.15e %.15e %.15e dX=%.10e stick=%.3e nev=%d\n", k + 1, y[0], y[1], y[3], y[2] - X0, lg.sticktime, lg.n);
        }
        return 0;
    }
    double z[3] = {args[0], args[1], args[2]};
    double nper = args[3];
    if (!strcmp(cmd, "orbit")) {
        int half = (int)args[4];
        int r = newton(&p, z, nper, half, DEL, 40, 1e-13, 0);
        printf("newton rc %d\n", r);
        report(&p, z, nper, half, DEL);
        return 0;
    }
    tf_kind = (int)args[4];
    tf_evidx = (int)args[5];
    double *pp = (!strcmp(pname, "rho")) ? &p.rho : &p.v;
    if (!strcmp(cmd, "scan")) {
        double a = args[6], b = args[7]; int st = (int)args[8];
        for (int i = 0; i <= st; i++) {
            *pp = a + (b - a) * i / st;
            int ok; double t = testfun(&p, z, nper, &ok);
            printf("%.12f %.12e ok=%d z=%.10f %.10f %.10f\n", *pp, t, ok, z[0], z[1], z[2]);
            fflush(stdout);
        }
        return 0;
    }
    if (!strcmp(cmd, "root")) {
        double a = args[6], b = args[7];
        double za[3], zb[3];
        int ok;
        memcpy(za, z, sizeof za);
        *pp = a; double fa = testfun(&p, za, nper, &ok); if (!ok) { printf("fail at a\n"); return 1; }
        memcpy(zb, za, sizeof zb);
        *pp = b; double fb = testfun(&p, zb, nper, &ok); if (!ok) { printf("fail at b\n"); return 1; }
        printf("f(a)=%.6e f(b)=%.6e\n", fa, fb);
        if (fa * fb > 0) { printf("no bracket\n"); return 1; }
        int side = 0;
        for (int it = 0; it < 100 && fabs(b - a) > 1e-14; it++) {
            double c = (a * fb - b * fa) / (fb - fa);
            if (!(c > fmin(a, b) && c < fmax(a, b))) c = 0.5 * (a + b);
            double zc[3];
            memcpy(zc, fabs(c - a) < fabs(c - b) ? za : zb, sizeof zc);
            *pp = c; double fc = testfun(&p, zc, nper, &ok);
            if (!ok) { printf("fail at c=%.15f\n", c); return 1; }
            printf("  it %d p=%.15f f=%.6e\n", it, c, fc);
            if (fc == 0) { a = b = c; break; }
            if ((fc > 0) == (fa > 0)) { a = c; fa = fc; memcpy(za, zc, sizeof za); if (side == 1) fb *= 0.5; side = 1; }
            else { b = c; fb = fc; memcpy(zb, zc, sizeof zb); if (side == -1) fa *= 0.5; side = -1; }
        }
        printf("ROOT %s = %.15f  (bracket %.3e)\n", pname, 0.5 * (a + b), fabs(b - a));
        *pp = 0.5 * (a + b);
        report(&p, za, nper, tf_kind == 2 || tf_kind == 3, DEL);
        return 0;
    }
    return 1;
}
