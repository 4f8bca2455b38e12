#!/usr/bin/python3
"""Fn and the draught against the roller's position, averaged over several passes: whether a pass
reaches a steady level, and where the full-contact window t1..t2 lies on it.

Usage: /usr/bin/python3 scripts/fn_profile.py NAME=PASS_H5[,PASS_H5...] [NAME=...]
           [--bin 0.05] [--plot OUT.png] [--csv OUT.csv] [--from X0 --to X1] [--before-stop]

For each group: the mean of Fn (and of the draught) over the samples of the contact period t0..t3
while the roller travels (not after it has stopped), whose roller centre x (m from the start wall; the
roller's bottom crosses the wall at x = 0) falls in each bin, averaged over the group's passes;
the mean position of t1 and t2; the window's Fn0; and, with --from/--to, the mean Fn over that
x range, per pass and over the group, which does not depend on where the detection put t1.
--plot draws Fn(x) of each group and its Fn0 over its window; --csv writes the bins
(group,x_m,passes,Fn_N,draught_N; x_m the bin's centre). With --before-stop, x is counted from
where the roller stops (x - x_stop, negative), which stands `roller.exit_gap_m` from the far
wall on every bed length: slices of different lengths then line up by their distance from the
far wall.
"""
import argparse
import math
import statistics

import h5py
import numpy as np


def load(path):
    with h5py.File(path, "r") as f:
        if "compaction" not in f:
            raise SystemExit(f"{path}: not a finished pass (no /compaction)")
        c = f["compaction"]
        a = c.attrs
        return dict(t=c["roller/time"][()], x=c["roller/x"][()], Fn=c["roller/Fn"][()],
                    draught=c["roller/draught"][()], t0=a["t0_s"], t1=a["t1_s"], t2=a["t2_s"],
                    t3=a["t3_s"], Fn0=float(a["Fn0_N"]))


def profile(passes, key, width):
    """Bin index -> mean over the passes of each pass's mean in the bin."""
    per_bin = {}
    for p in passes:
        m = travelling(p)
        bins = bin_of(p["x"][m], width)
        for b in np.unique(bins):
            per_bin.setdefault(int(b), []).append(float(p[key][m][bins == b].mean()))
    return {b: statistics.fmean(v) for b, v in sorted(per_bin.items())}


BEFORE_STOP = False


def travelling(p):
    """The samples of the contact period t0..t3 while the roller moves on (not those after it
    has stopped): past t2 too, where the far wall's influence shows."""
    return (p["t"] >= p["t0"]) & (p["t"] <= p["t3"]) & (p["x"] < p["x"].max() - 1e-6)


def bin_of(x, width):
    # A sample on a bin's edge goes to the bin after it, or with --before-stop (x <= 0) to the
    # one before it, so that the stop itself (x = 0) lies in the last bin of the travel.
    return np.floor(x / width + (-1e-9 if BEFORE_STOP else 1e-9)).astype(int)


def at(p, t):
    return float(np.interp(t, p["t"], p["x"]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("groups", nargs="+", help="NAME=PASS_H5[,PASS_H5...]")
    parser.add_argument("--bin", type=float, default=0.05, help="bin width along x (m)")
    parser.add_argument("--plot", help="PNG of Fn against x")
    parser.add_argument("--csv", help="CSV of the bins")
    parser.add_argument("--from", dest="x0", type=float)
    parser.add_argument("--to", dest="x1", type=float)
    parser.add_argument("--before-stop", action="store_true",
                        help="x counted from the roller's stop position")
    args = parser.parse_args()
    global BEFORE_STOP
    BEFORE_STOP = args.before_stop
    groups = []
    for g in args.groups:
        name, _, files = g.partition("=")
        if not files:
            raise SystemExit(f"{g}: expected NAME=PASS_H5[,PASS_H5...]")
        passes = [load(p) for p in files.split(",")]
        if BEFORE_STOP:
            for p in passes:
                p["x"] = p["x"] - p["x"].max()
        groups.append((name, passes))
    for key in ("Fn", "draught"):
        print(f"{key} (N, 1100 mm roller) per {args.bin * 1000:.0f} mm of roller position, "
              "at the bins' centres x (m):")
        for name, passes in groups:
            prof = profile(passes, key, args.bin)
            print(f"  {name} ({len(passes)} passes): " +
                  " ".join(f"{(b + 0.5) * args.bin:+.3f}:{v:.0f}" for b, v in prof.items()))
    for name, passes in groups:
        x1 = statistics.fmean(at(p, p["t1"]) for p in passes)
        x2 = statistics.fmean(at(p, p["t2"]) for p in passes)
        fn0 = [p["Fn0"] for p in passes]
        line = (f"{name}: window x {x1:+.3f} to {x2:+.3f} m (means), Fn0 "
                f"{statistics.fmean(fn0):.0f} N")
        if args.x0 is not None and args.x1 is not None:
            fixed = []
            for p in passes:
                m = travelling(p) & (p["x"] >= args.x0) & (p["x"] <= args.x1)
                if m.any():
                    fixed.append(float(p["Fn"][m].mean()))
            if fixed:
                se = (statistics.stdev(fixed) / math.sqrt(len(fixed))
                      if len(fixed) > 1 else float("nan"))
                line += (f"; Fn over x {args.x0:.2f}-{args.x1:.2f} m: "
                         f"{', '.join('%.0f' % v for v in fixed)}, mean "
                         f"{statistics.fmean(fixed):.0f} ± {se:.0f} N")
        print(line)
    if args.csv:
        with open(args.csv, "w") as out:
            out.write("group,x_m,passes,Fn_N,draught_N\n")
            for name, passes in groups:
                fn, dr = profile(passes, "Fn", args.bin), profile(passes, "draught", args.bin)
                counts = {}
                for p in passes:
                    m = travelling(p)
                    for b in np.unique(bin_of(p["x"][m], args.bin)):
                        counts[int(b)] = counts.get(int(b), 0) + 1
                for b in fn:
                    out.write(f"{name},{(b + 0.5) * args.bin:.3f},{counts[b]},{fn[b]:.1f},"
                              f"{dr[b]:.1f}\n")
        print(f"csv: {args.csv}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4.2))
        for name, passes in groups:
            prof = profile(passes, "Fn", args.bin)
            xs = [(b + 0.5) * args.bin for b in prof]
            line, = ax.plot(xs, list(prof.values()), marker="o", ms=3,
                            label=f"{name} ({len(passes)})")
            # The window and its mean: Fn0 drawn over t1..t2 (mean positions over the passes).
            x1 = statistics.fmean(at(p, p["t1"]) for p in passes)
            x2 = statistics.fmean(at(p, p["t2"]) for p in passes)
            ax.hlines(statistics.fmean(p["Fn0"] for p in passes), x1, x2,
                      color=line.get_color(), linestyles="--", lw=1.2)
        ax.set_xlabel("roller centre x from where it stops (m)" if BEFORE_STOP
                      else "roller centre x from the start wall (m)")
        ax.set_ylabel("Fn on the 1100 mm roller (N)")
        ax.set_title("Fn against the roller's position (dashed: Fn0 over the window t1..t2)")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
