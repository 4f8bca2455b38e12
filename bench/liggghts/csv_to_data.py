#!/usr/bin/env python3
"""Writes a packing CSV of spheres (x_m, y_m, z_m, radius_m; '#' comments) as a LIGGGHTS data
file (atom_style granular: id type diameter density x y z), for the LIGGGHTS side of the bench.
usage: csv_to_data.py BED.csv OUT.data [Lx Ly Lz] [density]"""
import csv
import sys

src, out = sys.argv[1], sys.argv[2]
lx, ly, lz = (float(v) for v in sys.argv[3:6]) if len(sys.argv) > 5 else (0.60, 0.30, 0.40)
rho = float(sys.argv[6]) if len(sys.argv) > 6 else 2600.0
rows = [r for r in csv.DictReader(l for l in open(src) if not l.lstrip().startswith("#"))]
with open(out, "w") as f:
    f.write(f"LIGGGHTS data: {len(rows)} spheres from {src}\n\n")
    f.write(f"{len(rows)} atoms\n1 atom types\n\n")
    f.write(f"0.0 {lx} xlo xhi\n0.0 {ly} ylo yhi\n0.0 {lz} zlo zhi\n\nAtoms\n\n")
    for i, r in enumerate(rows):
        d = 2 * float(r["radius_m"])
        f.write(f"{i + 1} 1 {d:.10e} {rho} {r['x_m']} {r['y_m']} {r['z_m']}\n")
print(f"{len(rows)} spheres written to {out}")
