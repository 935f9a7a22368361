#!/usr/bin/env python3
"""Usage: check_closed_form_csv.py CLOSED_FORM.csv M_SU M_CC G SKIP_TIMES

Checks the closed forms of `underact closed-form` against Newton's law, computed here
independently of the C++ Taylor arithmetic: accelerations by central second differences of
the CSV's own columns (error h^2/12 |x''''| ~ 1e-5 m/s^2 at h = 10 ms), rows within two samples
of a path corner (SKIP_TIMES, comma-separated: the accelerations' derivatives jump there)
skipped. Checked: the single pendulum (13), (17); the double pendulum's lower link (20), (22),
(23), its lengths, and the connector's balance in x and z, which fixes the climber (24) and the
main cable's tension (26). Each residual must stay below 1e-4 (m or N): a force balance of
~50 N off by 2 % misses by 1 N."""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from residuals import Residuals  # noqa: E402

rows = list(csv.DictReader(open(sys.argv[1])))
m_su, m_cc, g = map(float, sys.argv[2:5])
skip = [float(x) for x in sys.argv[5].split(",") if x]
col = lambda k: [float(r[k]) for r in rows]
t = col("t")
h = t[1] - t[0]
X, Z, H = col("p:x"), col("p:z"), col("p:h_cc")
xs, ls, Fs = col("single:x_cu"), col("single:l"), col("single:F_c")
xcc, zcc, xcu = col("double:x_cc"), col("double:z_cc"), col("double:x_cu")
l1, l2, F1, F2 = col("double:l1"), col("double:l2"), col("double:F_c1"), col("double:F_c2")


def dd(v, i):
    return (v[i + 1] - 2 * v[i] + v[i - 1]) / (h * h)


residuals = Residuals()
check = residuals.check


for i in range(1, len(rows) - 1):
    if any(abs(t[i] - c) <= 2.5 * h for c in skip):
        continue
    ax, az, axcc, azcc = dd(X, i), dd(Z, i), dd(xcc, i), dd(zcc, i)
    check("(13) single x_cu", xs[i] - (X[i] - ax * Z[i] / (az + g)))
    check("(17) single F_c", Fs[i] - (-m_su * ls[i] * (az + g) / Z[i]))
    check("(20) double x_cc", xcc[i] - (X[i] + ax * H[i] / (az + g)))
    check("(22) double z_cc", zcc[i] - (Z[i] + H[i]))
    check("(23) double F_c2", F2[i] - m_su * l2[i] * (az + g) / H[i])
    check("double l1", l1[i] - math.hypot(xcu[i] - xcc[i], zcc[i]))
    check("double l2", l2[i] - math.hypot(X[i] - xcc[i], Z[i] - zcc[i]))
    # the connector: m_cc a_cc = F_c1 (r_cu - r_cc)/l1 + F_c2 (r - r_cc)/l2 + m_cc g_vec
    check("connector x", m_cc * axcc - (F1[i] * (xcu[i] - xcc[i]) / l1[i]
                                         + F2[i] * (X[i] - xcc[i]) / l2[i]))
    check("connector z", m_cc * azcc - (F1[i] * (0.0 - zcc[i]) / l1[i]
                                         + F2[i] * (Z[i] - zcc[i]) / l2[i] - m_cc * g))
sys.exit(residuals.verdict(1e-4))
