#!/usr/bin/python3
"""Plots of `seedbed control` runs (docs/control.md), drawn from its HDF5 output.

    /usr/bin/python3 scripts/plot_control.py run.h5 --out DIR

Writes DIR/fig12.png, the paper's Fig. 12 panels (compact force against time: (a) force control,
(b) constant position; a panel is left out when the file has no run of its kind), and
DIR/<run>.png for every run: force and set point with the band, rod position and C0, and the
compactness along the track with the penetrometer readings.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    runs = []
    with h5py.File(path, "r") as f:
        for name in f["runs"]:
            g = f["runs"][name]
            s = {k: g["series"][k][:] for k in g["series"]}
            runs.append({
                "name": name,
                "controller": g.attrs["controller"],
                "speed": float(g.attrs["speed_mps"]),
                "band": float(g.attrs["band_N"]),
                "rod0": float(g.attrs["initial_rod_mm"]),
                "series": s,
                "readings_x": g["readings/position_m"][:],
                "readings_sc": g["readings/compactness_kPa"][:],
                "metrics": {k: float(v) for k, v in g["metrics"].attrs.items()},
            })
    return runs


def as_text(x):
    return x.decode() if isinstance(x, bytes) else str(x)


def fig12(runs, out):
    controlled = [r for r in runs if as_text(r["controller"]) != "constant"]
    constant = [r for r in runs if as_text(r["controller"]) == "constant"]
    panels = [(p, t) for p, t in ((controlled, "(a) force control"),
                                  (constant, "(b) constant position")) if p]
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 3.2 * len(panels)), squeeze=False)
    for ax, (group, title) in zip(axes[:, 0], panels):
        for r in group:
            s = r["series"]
            if as_text(r["controller"]) == "constant":
                label = f"z = {r['rod0']:.0f} mm, v = {r['speed']:.2f} m/s"
            else:
                f0 = s["setpoint_N"][-1]
                label = f"F0 = {f0:.0f} N, v = {r['speed']:.2f} m/s"
            line, = ax.plot(s["time_s"], s["force_N"], lw=0.6, label=label)
            if as_text(r["controller"]) != "constant":
                ax.plot(s["time_s"], s["setpoint_N"], color=line.get_color(), lw=1, ls="--")
                ax.fill_between(s["time_s"], s["setpoint_N"] - r["band"],
                                s["setpoint_N"] + r["band"], color=line.get_color(), alpha=0.12)
        ax.set_title(title)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("compact force (N)")
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig12.png"), dpi=130)
    plt.close(fig)


def run_plot(r, out):
    s = r["series"]
    m = r["metrics"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8.5))
    ax = axes[0]
    ax.plot(s["time_s"], s["force_N"], lw=0.5, color="C0", label="measured force")
    if np.all(np.isfinite(s["true_force_N"])):
        ax.plot(s["time_s"], s["true_force_N"], lw=0.8, color="C3", label="force without noise")
    if as_text(r["controller"]) != "constant":
        ax.plot(s["time_s"], s["setpoint_N"], "k--", lw=1, label="set point")
        ax.fill_between(s["time_s"], s["setpoint_N"] - r["band"], s["setpoint_N"] + r["band"],
                        color="k", alpha=0.08, label=f"±{r['band']:.0f} N")
    ax.set_ylabel("force (N)")
    title = f"{r['name']} ({as_text(r['controller'])}, v = {r['speed']:.2f} m/s)"
    if np.isfinite(m.get("within_band_fraction", np.nan)):
        title += f": {100 * m['within_band_fraction']:.1f} % within band"
    ax.set_title(title)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)

    ax = axes[1]
    ax.plot(s["time_s"], s["rod_mm"], color="C2", label="rod position z")
    ax.set_ylabel("z (mm)")
    ax2 = ax.twinx()
    if np.any(np.isfinite(s["c0_s"])):
        ax2.plot(s["time_s"], s["c0_s"], color="C1", lw=0.7, label="C0")
        ax2.set_ylabel("C0 (s)")
    ax.set_xlabel("time (s)")
    ax.grid(alpha=0.3)
    ax.set_title(f"rod travel {m['rod_travel_mm']:.1f} mm, {int(m['moves'])} moves, "
                 f"{int(m['rod_reversals'])} reversals")

    ax = axes[2]
    if np.any(np.isfinite(s["compactness_kPa"])):
        ax.plot(s["travel_m"], s["compactness_kPa"], lw=0.7, color="C4", label="SC along track")
    ax.plot(r["readings_x"], r["readings_sc"], "o", ms=3, color="k", label="penetrometer")
    ax.set_xlabel("position along the track (m)")
    ax.set_ylabel("SC (kPa)")
    ax.set_title(f"SC {m['sc_mean_kPa']:.0f} ± {m['sc_std_kPa']:.1f} kPa "
                 f"({m['sc_cv_percent']:.1f} %)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{r['name']}.png"), dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("h5")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    runs = load(a.h5)
    if not runs:
        raise SystemExit(f"{a.h5}: no runs")
    fig12(runs, a.out)
    for r in runs:
        run_plot(r, a.out)


if __name__ == "__main__":
    main()
