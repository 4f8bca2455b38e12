#!/usr/bin/python3
"""Figures of one roller pass (`seedbed compact --plot DIR`), drawn from its HDF5 file.

Usage: /usr/bin/python3 scripts/plot_pass.py PASS_H5 OUT_DIR [--probe I]

Writes into OUT_DIR:
  fig6_fn.png           Fn(t) on the roller (1100 mm) with the detected contact period t0..t3,
                        the full-contact window t1..t2 and its mean Fn0 (paper Fig. 6), and the
                        paper's Fn0 at this depth and speed (dashed)
  fig8_probe_force.png  Fp(t) of one probe (default: the one with the median SC) and the mean
                        over the probes (paper Fig. 8), with the penetration depth on a second
                        axis and the paper's SC at this depth and speed as a force (dashed)
Exits non-zero with a message on stderr if the file is not a finished pass.
"""
import argparse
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
        if "compaction" not in f:
            raise SystemExit(f"{path}: no /compaction group (not a finished `seedbed compact` pass)")
        g = f["compaction"]
        a = {k: g.attrs[k] for k in g.attrs}
        roller = {k: g["roller"][k][()] for k in ("time", "Fn")}
        probes = {k: g["probes"][k][()] for k in ("time", "depth", "force", "Fp_mean", "SC")}
    return a, roller, probes


def fig6(a, roller, out):
    v, h = float(a["speed_mps"]), float(a["depth_mm"])
    t, fn = roller["time"], roller["Fn"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, fn, "-", color="C0", lw=1, label="Fn (1100 mm roller)")
    t0, t1, t2, t3 = (float(a[k]) for k in ("t0_s", "t1_s", "t2_s", "t3_s"))
    ax.axvspan(t1, t2, color="C2", alpha=0.12, label=f"full contact t1..t2 = {t1:.3f}..{t2:.3f} s")
    for x, name in ((t0, "t0"), (t1, "t1"), (t2, "t2"), (t3, "t3")):
        ax.axvline(x, color="0.4", lw=0.8, ls=":")
        ax.text(x, 1.0, name, transform=ax.get_xaxis_transform(), ha="center", va="bottom",
                fontsize=8)
    fn0, sd = float(a["Fn0_N"]), float(a["Fn0_std_N"])
    ax.hlines(fn0, t1, t2, color="C3", lw=2, label=f"Fn0 = {fn0:.0f} N (std {sd:.0f} N)")
    ref = paper.fn0_N(h, v)
    if ref > 0:
        ax.axhline(ref, color="k", ls="--", lw=1, label=f"{paper.label(v)}: Fn0 = {ref:.0f} N")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("vertical force Fn (N)")
    ax.set_title(f"Roller force, v = {v:g} m/s, h = {h:g} mm (cf. paper Fig. 6)")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(out, "fig6_fn.png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def fig8(a, probes, out, probe):
    v, h = float(a["speed_mps"]), float(a["depth_mm"])
    t, force, mean, sc = probes["time"], probes["force"], probes["Fp_mean"], probes["SC"]
    if force.ndim != 2 or force.shape[0] == 0:
        raise SystemExit("the pass has no probe forces")
    if probe is None:
        probe = int(np.argsort(sc)[len(sc) // 2])
    if not 0 <= probe < force.shape[0]:
        raise SystemExit(f"--probe {probe}: the pass has probes 0..{force.shape[0] - 1}")
    area = np.pi * 0.006 ** 2
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, force[probe], "-", color="C0", lw=1,
            label=f"probe {probe}: SC = {sc[probe]:.0f} kPa")
    ax.plot(t, mean, "-", color="C3", lw=2,
            label=f"mean of {force.shape[0]} probes: SC = {float(a['SC_kPa']):.0f} kPa")
    ref = paper.sc_kPa(h, v)
    if ref > 0:
        ax.axhline(ref * 1e3 * area, color="k", ls="--", lw=1,
                   label=f"{paper.label(v)}: SC = {ref:.0f} kPa (as Fp,max = SC S)")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("probe force Fp (N)")
    ax.set_title(f"Penetrometer force, v = {v:g} m/s, h = {h:g} mm (cf. paper Fig. 8)")
    ax.grid(alpha=0.3)
    depth = probes["depth"]
    if len(depth) == len(t) and len(t) > 1:
        top = ax.secondary_xaxis(
            "top", functions=(lambda x: np.interp(x, t, depth * 1e3),
                              lambda d: np.interp(d, depth * 1e3, t)))
        top.set_xlabel("tip depth below the local surface (mm)")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    path = os.path.join(out, "fig8_probe_force.png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("pass_h5")
    p.add_argument("out_dir")
    p.add_argument("--probe", type=int, default=None, help="probe index for Fig. 8")
    args = p.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    a, roller, probes = load(args.pass_h5)
    print(fig6(a, roller, args.out_dir))
    print(fig8(a, probes, args.out_dir, args.probe))


if __name__ == "__main__":
    main()
