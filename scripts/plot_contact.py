#!/usr/bin/python3
"""Plot a `seedbed contact` forces CSV: normal force against overlap, coloured by branch, and the
tangential force against time when the contact has one.

    /usr/bin/python3 scripts/plot_contact.py forces.csv forces.png [--title TEXT]

Needs matplotlib (Debian: python3-matplotlib); draws with the Agg backend, no display needed.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"loading": "tab:red", "unloading": "tab:blue", "adhesive": "tab:green",
           "contact": "tab:blue", "separated": "tab:gray"}


def read(path):
    rows = {"time": [], "overlap": [], "fn": [], "ft": [], "branch": []}
    with open(path, newline="") as f:
        reader = csv.DictReader(line for line in f if not line.startswith("#"))
        for r in reader:
            rows["time"].append(float(r["time_s"]))
            rows["overlap"].append(float(r["overlap_m"]))
            rows["fn"].append(float(r["normal_force_N"]))
            rows["ft"].append(float(r["tangential_force_N"]))
            rows["branch"].append(r["branch"])
    if not rows["time"]:
        sys.exit(f"{path}: no rows")
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("png")
    parser.add_argument("--title", default="")
    args = parser.parse_args()
    d = read(args.csv)
    has_tangential = any(abs(v) > 0 for v in d["ft"])
    fig, axes = plt.subplots(1, 2 if has_tangential else 1, figsize=(11 if has_tangential else 6.5, 4.5),
                             squeeze=False)
    ax = axes[0][0]
    overlap_mm = [x * 1e3 for x in d["overlap"]]
    ax.plot(overlap_mm, d["fn"], color="0.75", linewidth=0.8, zorder=1)
    for name in dict.fromkeys(d["branch"]):
        idx = [i for i, b in enumerate(d["branch"]) if b == name]
        ax.scatter([overlap_mm[i] for i in idx], [d["fn"][i] for i in idx], s=4,
                   color=COLOURS.get(name, None), label=name, zorder=2)
    ax.axhline(0, color="black", linewidth=0.5)
    ax.set_xlabel("overlap [mm]")
    ax.set_ylabel("normal force on b [N]")
    ax.legend(markerscale=3)
    if has_tangential:
        ax2 = axes[0][1]
        ax2.plot(d["time"], d["ft"], color="tab:purple", linewidth=1)
        ax2.set_xlabel("time [s]")
        ax2.set_ylabel("tangential force on b [N]")
        ax2.axhline(0, color="black", linewidth=0.5)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.png, dpi=130)


if __name__ == "__main__":
    main()
