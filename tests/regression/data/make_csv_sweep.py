#!/usr/bin/python3
"""Writes csv_sweep.csv: a synthetic sweep for the fit regression test (FitRegression.CsvSweep).

The paper's fitted curves (SPEC section 4) at its three speeds and seven depths 0..120 mm, with
2 % multiplicative plus a small additive Gaussian scatter (5 N on Fn0, 3 kPa on SC, magnitudes
kept >= 0 as a DEM run gives at h = 0). SC_std_kPa is that scatter's standard deviation.
The file is stored; this script only documents how it was made:
    /usr/bin/python3 tests/regression/data/make_csv_sweep.py > tests/regression/data/csv_sweep.csv
"""
import math

import numpy as np

FN0 = {0.6: (4000, 0.009026), 1.0: (6025, 0.007269), 1.4: (8260, 0.006015)}
SC = {0.6: (-550.3, -0.03747), 1.0: (-517.8, -0.03762), 1.4: (-497.5, -0.03783)}

rng = np.random.default_rng(20200104)
print("# synthetic sweep from the paper's curves (tests/regression/data/make_csv_sweep.py)")
print("speed_mps,depth_mm,Fn0_N,SC_kPa,SC_std_kPa")
for v in (0.6, 1.0, 1.4):
    for h in range(0, 121, 20):
        f = FN0[v][0] * math.expm1(FN0[v][1] * h)
        s = SC[v][0] * math.expm1(SC[v][1] * h)
        z = rng.standard_normal(4)
        fn0 = abs(f * (1 + 0.02 * z[0]) + 5 * z[1])
        sc = abs(s * (1 + 0.02 * z[2]) + 3 * z[3])
        sd = math.hypot(0.02 * s, 3.0)
        print(f"{v},{h},{fn0:.2f},{sc:.2f},{sd:.2f}")
