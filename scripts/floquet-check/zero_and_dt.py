# smallest |multiplier| on stick orbits, and RK4 step-size convergence (dt 2e-4 vs 1e-4)
import csv, numpy as np
from floq import Model, jac_central, newton, sort_mod, match_diff, WN, L_M
def row(f, val): 
    rows=list(csv.DictReader(open(f))); return min(rows, key=lambda r: abs(float(r["value"])-val))
for f,base,val in [("runs/fig3a/branch.csv",dict(lam=3.6,v=0.8,h=1.5,omega=1.7,mu=0.01),0.81),
                   ("runs/stick/branch.csv",dict(lam=3.6,v=0.8,h=1.0,omega=1.7,mu=0.1),0.95)]:
    r=row(f,val); rho=float(r["value"])
    z0=np.array([float(r["theta_rad"]), float(r["theta_dot_rad_s"])/WN, float(r["x_dot_m_s"])/(L_M*WN)])
    out=[]
    for dt in (2e-4,1e-4):
        m=Model(base["lam"],rho,base["v"],base["h"],base["omega"],base["mu"],dt=dt)
        z,res,it=newton(m,z0,1); ev=sort_mod(np.linalg.eigvals(jac_central(m,z,1,1e-6))); out.append(ev)
        print(f, rho, "dt",dt, ev, "min|mult|=%.1e"%abs(ev[-1]))
    print("  dt change:", "%.1e"%match_diff(*out))
