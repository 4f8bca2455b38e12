#!/usr/bin/python3
"""Where a pass moved the soil: the mean displacement of the clumps between the settled bed and
the end of the pass, by their starting position along the travel (x) and height (z).

Usage: /usr/bin/python3 scripts/soil_displacement.py PASS_H5 [PASS_H5 ...] [--bed BED_H5 ...]
           [--xbin 0.1] [--zbin 0.05] [--csv OUT.csv] [--plot OUT.png]

The starting positions are the pass file's first frame when it has one at t = 0 (passes write
the bed as their first frame), else the clumps of the bed file given with --bed (one per pass,
in the same order). The end is the pass file's last frame. Several passes are averaged bin by
bin. Prints, per x bin, the mean forward (dx) and vertical (dz) displacement in mm of the clumps
that started in each z bin, and the change of the clump count in the x bin (where soil piled up
or was carried away). --csv writes x_m,z_m,clumps,dx_mm,dz_mm (bin centres); --plot draws dx
and dz as two maps with the roller's stop marked.
"""
import argparse

import h5py
import numpy as np


def load(path, bed):
    with h5py.File(path, "r") as f:
        if "compaction" not in f:
            raise SystemExit(f"{path}: not a finished pass (no /compaction)")
        pos = f["particles/clumps/position"]
        ids = f["particles/clumps/id"][()]
        end = pos["value"][-1]
        stop = float(f["compaction/roller/x"][()].max())
        if bed is None:
            if pos["time"].shape[0] < 2 or pos["time"][0] != 0:
                raise SystemExit(f"{path}: no frame at t = 0; give its bed with --bed")
            start = pos["value"][0]
        else:
            with h5py.File(bed, "r") as b:
                if not np.array_equal(b["clumps/id"][()], ids):
                    raise SystemExit(f"{bed}: not the bed of {path} (other clumps)")
                start = b["clumps/position"][()]
    return start, end, stop


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("passes", nargs="+")
    ap.add_argument("--bed", nargs="*", default=None)
    ap.add_argument("--xbin", type=float, default=0.1)
    ap.add_argument("--zbin", type=float, default=0.05)
    ap.add_argument("--csv")
    ap.add_argument("--plot")
    args = ap.parse_args()
    if args.bed is not None and len(args.bed) != len(args.passes):
        raise SystemExit("--bed needs one bed file per pass")
    sums = {}  # (ix, iz) -> [clumps, dx, dz] summed over passes of per-pass means
    counts = {}  # ix -> [start count, end count] summed over passes
    stops = []
    for k, path in enumerate(args.passes):
        start, end, stop = load(path, args.bed[k] if args.bed else None)
        stops.append(stop)
        ix = np.floor(start[:, 0] / args.xbin).astype(int)
        iz = np.floor(start[:, 2] / args.zbin).astype(int)
        d = end - start
        for key in set(zip(ix.tolist(), iz.tolist())):
            m = (ix == key[0]) & (iz == key[1])
            s = sums.setdefault(key, [0, 0.0, 0.0, 0])
            s[0] += int(m.sum())
            s[1] += float(d[m, 0].mean())
            s[2] += float(d[m, 2].mean())
            s[3] += 1
        ix_end = np.floor(end[:, 0] / args.xbin).astype(int)
        for i in np.unique(ix):
            c = counts.setdefault(int(i), [0, 0])
            c[0] += int((ix == i).sum())
            c[1] += int((ix_end == i).sum())
    n = len(args.passes)
    xs = sorted({k[0] for k in sums})
    zs = sorted({k[1] for k in sums})
    print(f"{n} pass(es); the roller stops at x = {np.mean(stops):.3f} m")
    print("dx/dz (mm) of the clumps that started at each height z (m, bin start) and x (m, rows)")
    print("x \\ z " + "".join(f"{z * args.zbin:>13.2f}" for z in zs) + "   clumps start->end")
    for i in xs:
        cells = []
        for j in zs:
            s = sums.get((i, j))
            cells.append(f"{s[1] / s[3] * 1e3:6.1f}/{s[2] / s[3] * 1e3:6.1f}" if s else " " * 13)
        c = counts[i]
        print(f"{i * args.xbin:5.2f} " + "".join(cells) + f"   {c[0] / n:.0f} -> {c[1] / n:.0f}")
    if args.csv:
        with open(args.csv, "w") as f:
            f.write("x_m,z_m,clumps,dx_mm,dz_mm\n")
            for (i, j), s in sorted(sums.items()):
                f.write(f"{(i + 0.5) * args.xbin:.4f},{(j + 0.5) * args.zbin:.4f},{s[0] / s[3]:.1f},"
                        f"{s[1] / s[3] * 1e3:.3f},{s[2] / s[3] * 1e3:.3f}\n")
    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        grid = np.full((2, len(zs), len(xs)), np.nan)
        for (i, j), s in sums.items():
            grid[0, zs.index(j), xs.index(i)] = s[1] / s[3] * 1e3
            grid[1, zs.index(j), xs.index(i)] = s[2] / s[3] * 1e3
        extent = [xs[0] * args.xbin, (xs[-1] + 1) * args.xbin, zs[0] * args.zbin,
                  (zs[-1] + 1) * args.zbin]
        fig, axes = plt.subplots(2, 1, figsize=(max(6, 3 * (extent[1] - extent[0])), 6),
                                 sharex=True)
        for ax, g, name in zip(axes, grid, ["forward dx", "vertical dz"]):
            im = ax.imshow(g, origin="lower", extent=extent, aspect="auto", cmap="coolwarm",
                           vmin=-np.nanmax(abs(g)), vmax=np.nanmax(abs(g)))
            ax.axvline(np.mean(stops), color="k", ls="--", lw=1)
            ax.set_ylabel("start height z (m)")
            ax.set_title(f"{name} (mm), {n} pass(es); dashed: where the roller stops")
            fig.colorbar(im, ax=ax)
        axes[-1].set_xlabel("start position x (m from the start wall)")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)


if __name__ == "__main__":
    main()
