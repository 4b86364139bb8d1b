# The root of a squared amplitude (travel per period, or a period-2 split) at 0:
# Lagrange polynomials through the last k points of a `caps scan`, for k = 2..6.
import sys
pts=[tuple(map(float,l.split()[:2])) for l in open(sys.argv[1])]
def root(pts):
    xs=[p[0] for p in pts]; ys=[p[1]**2 for p in pts]
    def f(t):
        s=0
        for i in range(len(xs)):
            L=1
            for j in range(len(xs)):
                if j!=i: L*=(t-xs[j])/(xs[i]-xs[j])
            s+=ys[i]*L
        return s
    a,b=xs[-1],xs[-1]+2e-4
    for _ in range(200):
        c=0.5*(a+b)
        if (f(c)>0)==(f(a)>0): a=c
        else: b=c
    return c
for k in (2,3,4,5,6):
    print(k, "%.12f"%root(pts[-k:]))
