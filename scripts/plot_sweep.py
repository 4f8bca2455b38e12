#!/usr/bin/python3
"""Figures of a depth x speed sweep (`seedbed sweep --plot DIR`), drawn from its HDF5 file.

Usage: /usr/bin/python3 scripts/plot_sweep.py SWEEP_H5 OUT_DIR

Reads /results (the finished points) and writes into OUT_DIR, each figure with the paper's
fitted curves dashed in the colour of the matching speed or depth (SPEC section 4; between and
beyond the paper's 0.6, 1.0 and 1.4 m/s the curves are interpolated linearly in v):
  fig7a_fn0_vs_depth.png   Fn0 against h, one colour per speed     (paper Fig. 7a)
  fig7b_fn0_vs_speed.png   Fn0 against v, one colour per depth     (paper Fig. 7b)
  fig9a_sc_vs_depth.png    SC against h, one colour per speed      (paper Fig. 9a)
  fig9b_sc_vs_speed.png    SC against v, one colour per depth      (paper Fig. 9b)
  fig10_sc_vs_fn0.png      SC against Fn0, one colour per speed    (paper Fig. 10)
Error bars: Fn0_std_N and SC_std_kPa (standard errors), when the file has them.
Exits non-zero with a message on stderr if the file has no finished points.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import seedbed_paper as paper  # noqa: E402


def load(path):
    with h5py.File(path, "r") as f:
        if "results" not in f:
            raise SystemExit(f"{path}: no /results group (not a `seedbed sweep` file)")
        g = f["results"]
        r = {k: g[k][()] for k in g if g[k].dtype.kind == "f"}
    if len(r.get("Fn0_N", [])) == 0:
        raise SystemExit(f"{path}: the sweep has no finished points to plot")
    return r


def by(r, key):
    """Indices of the rows for each distinct value of column `key`, ascending."""
    values = np.unique(r[key])
    return [(v, np.where(r[key] == v)[0]) for v in values]


def points(ax, x, y, err, colour, label):
    order = np.argsort(x)
    x, y = x[order], y[order]
    if err is not None:
        ax.errorbar(x, y, yerr=err[order], fmt="o-", ms=4, lw=1, capsize=2, color=colour,
                    label=label)
    else:
        ax.plot(x, y, "o-", ms=4, lw=1, color=colour, label=label)


def save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(path)


def against_depth(r, out, column, sigma, ylabel, name, title, curve):
    fig, ax = plt.subplots(figsize=(7, 5))
    h_max = max(120.0, float(np.max(r["depth_mm"])))
    hh = np.linspace(0, h_max, 121)
    for i, (v, rows) in enumerate(by(r, "speed_mps")):
        c = f"C{i % 10}"
        err = r[sigma][rows] if sigma in r else None
        points(ax, r["depth_mm"][rows], r[column][rows], err, c, f"DEM, v = {v:g} m/s")
        ax.plot(hh, [curve(h, v) for h in hh], "--", lw=1, color=c,
                label=f"{paper.label(v)}, v = {v:g} m/s")
    ax.set_xlabel("compaction depth h (mm)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, name)


def against_speed(r, out, column, sigma, ylabel, name, title, curve):
    fig, ax = plt.subplots(figsize=(7, 5))
    lo = min(0.4, float(np.min(r["speed_mps"])))
    hi = max(1.4, float(np.max(r["speed_mps"])))
    vv = np.linspace(lo, hi, 101)
    for i, (h, rows) in enumerate(by(r, "depth_mm")):
        c = f"C{i % 10}"
        err = r[sigma][rows] if sigma in r else None
        points(ax, r["speed_mps"][rows], r[column][rows], err, c, f"DEM, h = {h:g} mm")
        if h > 0:
            ax.plot(vv, [curve(h, v) for v in vv], "--", lw=1, color=c, label=f"paper, h = {h:g} mm")
    ax.set_xlabel("forward speed v (m/s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    save(fig, out, name)


def sc_vs_fn0(r, out):
    fig, ax = plt.subplots(figsize=(7, 5))
    hh = np.linspace(0, 120, 121)
    for i, (v, rows) in enumerate(by(r, "speed_mps")):
        c = f"C{i % 10}"
        order = rows[np.argsort(r["Fn0_N"][rows])]
        xerr = r["Fn0_std_N"][order] if "Fn0_std_N" in r else None
        yerr = r["SC_std_kPa"][order] if "SC_std_kPa" in r else None
        ax.errorbar(r["Fn0_N"][order], r["SC_kPa"][order], xerr=xerr, yerr=yerr, fmt="o", ms=4,
                    capsize=2, color=c, label=f"DEM, v = {v:g} m/s")
        ax.plot([paper.fn0_N(h, v) for h in hh], [paper.sc_kPa(h, v) for h in hh], "--", lw=1,
                color=c, label=f"{paper.label(v)}, v = {v:g} m/s (h = 0..120 mm)")
    ax.set_xlabel("Fn0 (N)")
    ax.set_ylabel("SC (kPa)")
    ax.set_title("Compactness against compaction force (cf. paper Fig. 10)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, out, "fig10_sc_vs_fn0.png")


def main():
    if len(sys.argv) != 3:
        raise SystemExit("usage: plot_sweep.py SWEEP_H5 OUT_DIR")
    path, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    r = load(path)
    against_depth(r, out, "Fn0_N", "Fn0_std_N", "Fn0 (N)", "fig7a_fn0_vs_depth.png",
                  "Compaction force against depth (cf. paper Fig. 7a)", paper.fn0_N)
    against_speed(r, out, "Fn0_N", "Fn0_std_N", "Fn0 (N)", "fig7b_fn0_vs_speed.png",
                  "Compaction force against speed (cf. paper Fig. 7b)", paper.fn0_N)
    against_depth(r, out, "SC_kPa", "SC_std_kPa", "SC (kPa)", "fig9a_sc_vs_depth.png",
                  "Compactness against depth (cf. paper Fig. 9a)", paper.sc_kPa)
    against_speed(r, out, "SC_kPa", "SC_std_kPa", "SC (kPa)", "fig9b_sc_vs_speed.png",
                  "Compactness against speed (cf. paper Fig. 9b)", paper.sc_kPa)
    sc_vs_fn0(r, out)


if __name__ == "__main__":
    main()
