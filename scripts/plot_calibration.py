#!/usr/bin/python3
"""Draws the figures of a `seedbed calibrate` result from its HDF5 file.

Usage: /usr/bin/python3 scripts/plot_calibration.py CALIB_H5 OUT_DIR

Writes (and prints "wrote PATH" for each):
  OUT_DIR/observations.png  measured against simulated: the DEM run at the calibrated parameters
                            and the surrogate there, with the measurement std as error bars and
                            the 1:1 line, one panel per quantity (SC, Fn0); below, the
                            normalised residuals (DEM - measured) / std per observation
  OUT_DIR/correlation.png   the correlation matrix of the calibrated parameters
  OUT_DIR/rounds.png        every DEM run's misfit by round and each parameter against the
                            misfit (the optimum marked)
Exits non-zero with a message on stderr if the file is not a finished calibration.
"""
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def strings(ds):
    return [s.decode() if isinstance(s, bytes) else str(s) for s in ds[()]]


def observations_figure(f, out):
    obs = f["problem/observations"]
    quantity = strings(obs["quantity"])
    label = strings(obs["label"])
    res = f["result"]
    measured, sigma = res["measured"][()], res["sigma"][()]
    simulated, surrogate = res["simulated"][()], res["surrogate"][()]
    kinds = [q for q in ("SC_kPa", "Fn0_N") if q in quantity]
    fig, axes = plt.subplots(2, len(kinds), figsize=(5.5 * len(kinds), 8.5), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 2]})
    for c, q in enumerate(kinds):
        idx = [i for i, x in enumerate(quantity) if x == q]
        ax = axes[0][c]
        m, s = measured[idx], sigma[idx]
        ax.errorbar(m, simulated[idx], xerr=s, fmt="o", ms=5, capsize=2,
                    label="DEM at the calibrated parameters")
        ax.plot(m, surrogate[idx], "x", ms=6, color="C1", label="surrogate at the optimum")
        lo = min(np.min(m - s), np.min(simulated[idx]), np.min(surrogate[idx]))
        hi = max(np.max(m + s), np.max(simulated[idx]), np.max(surrogate[idx]))
        pad = 0.05 * (hi - lo if hi > lo else 1)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", lw=1, label="1:1")
        unit = "kPa" if q == "SC_kPa" else "N"
        name = "SC" if q == "SC_kPa" else "Fn0"
        ax.set_xlabel(f"measured {name} [{unit}]")
        ax.set_ylabel(f"simulated {name} [{unit}]")
        ax.set_title(f"{name}: measured against simulated")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        ax2 = axes[1][c]
        r = (simulated[idx] - m) / s
        ax2.bar(range(len(idx)), r, color="C0")
        ax2.axhline(0, color="k", lw=0.8)
        for y in (-2, 2):
            ax2.axhline(y, color="grey", lw=0.8, ls=":")
        ax2.set_xticks(range(len(idx)))
        ax2.set_xticklabels([label[i].split(" at ", 1)[-1] for i in idx], rotation=60,
                            ha="right", fontsize=7)
        ax2.set_ylabel("(DEM - measured) / std")
    chi2 = res.attrs["chi2"]
    fig.suptitle(f"seedbed calibrate: chi2 = {chi2:.3g} over {len(measured)} observations")
    fig.tight_layout()
    path = f"{out}/observations.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def correlation_figure(f, out):
    names = strings(f["problem/parameters/name"])
    res = f["result"]
    if "correlation" not in res:
        return None
    corr = res["correlation"][()]
    theta, std = res["theta"][()], res["std"][()]
    n = len(names)
    fig, ax = plt.subplots(figsize=(1.3 * n + 3, 1.1 * n + 2))
    im = ax.imshow(corr, vmin=-1, vmax=1, cmap="RdBu_r")
    for i in range(n):
        for j in range(n):
            ax.text(j, i, f"{corr[i, j]:.2f}", ha="center", va="center",
                    color="white" if abs(corr[i, j]) > 0.6 else "black", fontsize=9)
    ax.set_xticks(range(n))
    ax.set_yticks(range(n))
    ax.set_xticklabels(names, rotation=30, ha="right")
    ax.set_yticklabels([f"{a}\n{t:.4g} ± {s:.2g}" for a, t, s in zip(names, theta, std)],
                       fontsize=8)
    fig.colorbar(im, ax=ax, label="correlation")
    ax.set_title("parameter correlations at the optimum")
    fig.tight_layout()
    path = f"{out}/correlation.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def rounds_figure(f, out):
    names = strings(f["problem/parameters/name"])
    pts = f["points"]
    status = strings(pts["status"])
    done = np.array([s == "done" for s in status])
    if not done.any():
        return None
    obs = pts["observations"][()]
    measured = f["problem/observations/value"][()]
    sd = f["problem/observations/std"][()]
    chi2 = np.where(done, np.nansum(((obs - measured) / sd) ** 2, axis=1), np.nan)
    rounds = pts["round"][()]
    roles = strings(pts["role"])
    theta = pts["theta"][()]
    chosen = int(f["result"].attrs["chosen_point"])
    n = len(names)
    fig, axes = plt.subplots(1, n + 1, figsize=(3.3 * (n + 1), 3.6), squeeze=False)
    ax = axes[0][0]
    confirm = np.array([r == "confirm" for r in roles])
    ax.semilogy(rounds[done & ~confirm], chi2[done & ~confirm], "o", ms=4, alpha=0.6,
                label="design runs")
    ax.semilogy(rounds[done & confirm], chi2[done & confirm], "s", ms=6, color="C3",
                label="confirmation runs")
    ax.set_xlabel("round")
    ax.set_ylabel("misfit chi2")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    for j in range(n):
        ax = axes[0][j + 1]
        ax.semilogy(theta[done, j], chi2[done], "o", ms=4, alpha=0.6)
        ax.semilogy([theta[chosen, j]], [chi2[chosen]], "*", ms=14, color="C3")
        ax.set_xlabel(names[j])
        ax.grid(alpha=0.3)
    fig.tight_layout()
    path = f"{out}/rounds.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_calibration.py CALIB_H5 OUT_DIR")
    try:
        f = h5py.File(sys.argv[1], "r")
    except OSError as e:
        sys.exit(f"{sys.argv[1]}: {e}")
    with f:
        if "result" not in f:
            sys.exit(f"{sys.argv[1]}: no /result: the calibration has not finished")
        for fn in (observations_figure, correlation_figure, rounds_figure):
            path = fn(f, sys.argv[2])
            if path:
                print(f"wrote {path}")


if __name__ == "__main__":
    main()
