#!/usr/bin/python3
"""Draws the figures of `seedbed fit --plot DIR` from DIR/plot_data.json.

Usage: /usr/bin/python3 scripts/plot_fit.py PLOT_DATA_JSON OUT_DIR

The C++ side evaluates every curve (fits, their 2-standard-error bands, the paper's curves), so
this script only draws. One PNG per figure in plot_data.json["figures"]:
  layout "panels":  one column per panel (data, fit with band, paper's curve dashed) with the
                    residuals of the fit below
  layout "overlay": every panel on one axes, one colour per panel
Exits non-zero with a message on stderr if the input is unreadable or a figure cannot be drawn.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def draw_panel(ax, panel, colour=None, overlay=False):
    """Draws one panel. `colour` gives everything one colour (overlay figures); otherwise a
    panel with several point groups (one per speed) draws its fit in black and the paper's
    curves in the colours of the point groups."""
    groups = panel.get("points", [])
    several = len(groups) > 1
    fit_colour = colour or ("k" if several else "C0")
    for i, pts in enumerate(groups):
        c = colour or f"C{i}"
        if "sigma" in pts:
            ax.errorbar(pts["x"], pts["y"], yerr=pts["sigma"], fmt="o", ms=4, color=c,
                        capsize=2, label=pts["label"])
        else:
            ax.plot(pts["x"], pts["y"], "o", ms=4, color=c, label=pts["label"])
    band = panel.get("band")
    if band is not None:
        ax.fill_between(band["x"], band["lo"], band["hi"], color=fit_colour, alpha=0.15, lw=0,
                        label=None if overlay else band["label"])
    paper_index = 0
    for curve in panel.get("curves", []):
        label = None if overlay else curve["label"]
        if curve["style"] == "fit":
            ax.plot(curve["x"], curve["y"], "-", color=fit_colour, label=label)
        else:
            c = colour or (f"C{paper_index}" if several else "k")
            ax.plot(curve["x"], curve["y"], "--", color=c, lw=1, label=label)
            paper_index += 1
    if not overlay and "fit_text" in panel:
        ax.text(0.03, 0.97, panel["fit_text"], transform=ax.transAxes, va="top", ha="left",
                fontsize=7, family="monospace",
                bbox=dict(boxstyle="round", fc="white", ec="0.8", alpha=0.9))


def draw_figure(name, fig_data, out_dir):
    panels = fig_data["panels"]
    if fig_data["layout"] == "overlay":
        fig, ax = plt.subplots(figsize=(7, 5))
        for i, panel in enumerate(panels):
            draw_panel(ax, panel, colour=f"C{i % 10}", overlay=True)
        ax.plot([], [], "k-", label="fit (band: ± 2 se)")
        ax.plot([], [], "k--", lw=1, label="paper")
        ax.set_xlabel(fig_data["x_label"])
        ax.set_ylabel(fig_data["y_label"])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    else:
        n = len(panels)
        fig, axes = plt.subplots(2, n, figsize=(max(6.0, 4.2 * n), 6), squeeze=False,
                                 gridspec_kw={"height_ratios": [3, 1]}, sharex="col")
        for i, panel in enumerate(panels):
            ax, res = axes[0][i], axes[1][i]
            draw_panel(ax, panel)
            ax.set_title(panel["title"], fontsize=9)
            ax.set_ylabel(fig_data["y_label"])
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc="lower right")
            r = panel.get("residuals")
            if r is not None:
                res.axhline(0, color="0.5", lw=0.8)
                res.plot(r["x"], r["y"], "o", ms=3, color="C0")
            res.set_xlabel(fig_data["x_label"])
            res.set_ylabel("residual")
            res.grid(alpha=0.3)
    fig.suptitle(fig_data["title"], fontsize=10)
    fig.tight_layout()
    path = f"{out_dir}/{name}.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_fit.py PLOT_DATA_JSON OUT_DIR\n")
        return 2
    with open(argv[1], encoding="utf-8") as f:
        data = json.load(f)
    for name, fig_data in data["figures"].items():
        draw_figure(name, fig_data, argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
