#!/usr/bin/env python3
"""Usage: check_crane_inverse_csv.py TIMESERIES.csv M_T J_D R_D M_L G

Checks `underact inverse` on the overhead crane (examples/overhead_crane.yaml, whose parameters
are the arguments) against the equations of motion written out here, not by the solver:
backward Euler makes y_k = (q_k - q_{k-1})/h and the accelerations (y_k - y_{k-1})/h exactly,
so from the CSV's own vd: and qd: columns each step must satisfy
  trolley + load, horizontal momentum: F_t = m_t a_t + m_L a_xL
  drum:                                tau = J a_theta - r lambda
  load:  m_L a_xL = -lambda (x_L - x_t)/l,  m_L (a_zL + g) = -lambda z_L / l
to the Newton tolerance (scaled residual 1e-10, row scales ~M/h: ~1e-7 N); 1e-6 N is allowed.
Wrong dynamics of 2 % miss by tens of mN."""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from residuals import Residuals  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
m_t, J, r, m_L, g = map(float, sys.argv[2:7])
col = lambda k: [float(x[k]) for x in rows]
t = col("t")
h = t[1] - t[0]
xt, th, xL, zL = col("qd:x_t"), col("qd:theta"), col("qd:x_L"), col("qd:z_L")
vt, vth, vxL, vzL = col("vd:x_t"), col("vd:theta"), col("vd:x_L"), col("vd:z_L")
Ft, tau, lam = col("u:F_t"), col("u:tau"), col("lambda:rope")
residuals = Residuals()
check = residuals.check


for k in range(1, len(rows)):
    check("positions: q_k - q_k-1 - h y_k", max(abs(a[k] - a[k - 1] - h * v[k]) for a, v in
                                                 ((xt, vt), (th, vth), (xL, vxL), (zL, vzL))))
    at, ath = (vt[k] - vt[k - 1]) / h, (vth[k] - vth[k - 1]) / h
    ax, az = (vxL[k] - vxL[k - 1]) / h, (vzL[k] - vzL[k - 1]) / h
    l = math.hypot(xL[k] - xt[k], zL[k])
    check("horizontal momentum", Ft[k] - (m_t * at + m_L * ax))
    check("drum", tau[k] - (J * ath - r * lam[k]))
    check("load x", m_L * ax + lam[k] * (xL[k] - xt[k]) / l)
    check("load z", m_L * (az + g) + lam[k] * zL[k] / l)
sys.exit(residuals.verdict(1e-6))
