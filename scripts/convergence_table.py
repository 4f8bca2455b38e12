#!/usr/bin/python3
"""Table of the convergence study (scripts/convergence_study.sh): Fn0 and SC of every variant
and their change against the base slice with the same number of probes, with the probes'
standard error of SC.
  convergence_table.py [OUT] [--earlier CSV]
--earlier adds the per-bed results recorded in CSV (docs/data/convergence_beds.csv: the passes
of earlier sessions, whose files are gone) to those of the seeded passes found in OUT; a pass
in OUT replaces the row of the same variant, seed and depth."""
import argparse
import csv
import math

import h5py

parser = argparse.ArgumentParser()
parser.add_argument("out", nargs="?", default="out/convergence")
parser.add_argument("--earlier", help="CSV of per-bed results: variant,seed,depth_mm,Fn0_N,SC_kPa")
args = parser.parse_args()
out = args.out
names = ["base", "base_approach1um", "base_probe_dt", "base_dt_rayleigh", "base_dt2", "base_dt4",
         "base_seed2", "deep",
         "shallow", "shallow_probe_dt", "shallow_long_probe_dt", "shallow_wide", "shallow_wide2",
         "shallow_long", "shallow_seed2",
         "base_p19", "shallow_p19",
         "shallow_wide_p19", "shallow_wide2_p19", "shallow_dt2_p19", "shallow_seed2_p19"]
# Each variant against the default slice with the same probes, or, for the variants of the
# 0.2 m deep slice, against that slice.
def reference(name):
    if name == "base_dt_rayleigh":  # its probes run at the Rayleigh bound too
        return "base_probe_dt"
    if name == "shallow_long_probe_dt":
        return "shallow_probe_dt"
    probes = "_p19" if name.endswith("_p19") else ""
    if name.startswith("shallow") and name not in ("shallow", "shallow_p19"):
        return "shallow" + probes
    return "base" + probes
rows = {}
for name in names:
    for depth in (40, 100):
        try:
            with h5py.File(f"{out}/{name}.h{depth}.h5", "r") as f:
                a = f["compaction"].attrs
                s = f["summary"].attrs
                sc = f["compaction/probes/SC"][()]
                rows[(name, depth)] = dict(Fn0=a["Fn0_N"], SC=a["SC_kPa"], probes=len(sc), sc=sc,
                                           SC_se=sc.std(ddof=1) / math.sqrt(len(sc)),
                                           spheres=int(a["spheres"]), wall=s["wall_s"],
                                           steps=int(s["steps"]))
        except (OSError, KeyError):
            pass
print("| variant | h (mm) | probes | spheres | Fn0 (N) | change | SC (kPa) | change | "
      "SC std. error | wall (s) | steps |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for name in names:
    base = reference(name)
    for depth in (40, 100):
        r = rows.get((name, depth))
        b = rows.get((base, depth))
        if not r:
            continue
        same = name == base or not b
        dF = "" if same else f"{100 * (r['Fn0'] / b['Fn0'] - 1):+.1f} %"
        dS = "" if same else f"{100 * (r['SC'] / b['SC'] - 1):+.1f} %"
        print(f"| {name} | {depth} | {r['probes']} | {r['spheres']} | {r['Fn0']:.0f} | {dF} | "
              f"{r['SC']:.0f} | {dS} | {r['SC_se']:.0f} | {r['wall']:.0f} | {r['steps']} |")
# Passes with the same roller phase (the same Fn0 to the bit: only the probe phase differs) are
# compared probe by probe: the mean of the per-probe differences and its standard error.
for name in names:
    base = reference(name)
    for depth in (40, 100):
        r, b = rows.get((name, depth)), rows.get((base, depth))
        if not r or not b or name == base or r["Fn0"] != b["Fn0"] or len(r["sc"]) != len(b["sc"]):
            continue
        d = r["sc"] - b["sc"]
        se = d.std(ddof=1) / math.sqrt(len(d))
        print(f"paired {name} - {base} at h = {depth} mm: SC_i {100 * d.mean() / b['sc'].mean():+.1f} % "
              f"+- {100 * se / b['sc'].mean():.1f} % ({d.mean():+.1f} +- {se:.1f} kPa over "
              f"{len(d)} probes)")

# Several beds per setting (SEEDS=... scripts/convergence_study.sh): VARIANT_sN.hDEPTH.h5 with
# its bed VARIANT_sN.bed.h5 (or the bed of the variant it derives from). Per setting: every
# bed's density, Fn0 and SC, then their mean, the standard deviation between beds and the
# standard error of the mean, and the mean's change against the 0.2 m or 0.3 m slice's.
import glob
import re
import statistics

seeded = {}
for path in sorted(glob.glob(f"{out}/*_s[0-9]*.h*.h5")):
    m = re.match(r"(.+)_s(\d+)\.h(\d+)\.h5$", path.split("/")[-1])
    if not m:
        continue
    name, seed, depth = m.group(1), int(m.group(2)), int(m.group(3))
    try:
        with h5py.File(path, "r") as f:
            if "compaction" not in f:
                continue
            a = f["compaction"].attrs
            row = dict(seed=seed, Fn0=float(a["Fn0_N"]), SC=float(a["SC_kPa"]),
                       spheres=int(a["spheres"]))
    except (OSError, KeyError):
        continue
    row["density"] = row["phi"] = None
    # The bed of the variant, or of the variant it derives from (deep_p4 runs on deep's beds,
    # deep_long3_gap_p4 on deep_long3's).
    for bed_name in (name, re.sub(r"_p\d+$", "", name), re.sub(r"_(gap|zone[0-9br]+)(_p\d+)?$", "", name)):
        try:
            with h5py.File(f"{out}/{bed_name}_s{seed}.bed.h5", "r") as b:
                attrs = b["extra/scenario/bed"].attrs
                row["density"] = float(attrs["bulk_density_kg_m3"])
                row["phi"] = float(attrs["solid_fraction"])
            break
        except (OSError, KeyError):
            pass
    seeded.setdefault((name, depth), []).append(row)
if args.earlier:
    with open(args.earlier) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            key = (r["variant"], int(r["depth_mm"]))
            seed = int(r["seed"])
            if any(x["seed"] == seed for x in seeded.get(key, [])):
                continue  # the pass in OUT stands
            seeded.setdefault(key, []).append(dict(seed=seed, Fn0=float(r["Fn0_N"]),
                                                   SC=float(r["SC_kPa"]), spheres=None,
                                                   density=None, phi=None))

def summary(values):
    mean = statistics.fmean(values)
    sd = statistics.stdev(values) if len(values) > 1 else float("nan")
    return mean, sd, sd / math.sqrt(len(values))

if seeded:
    print()
    print("| setting | h (mm) | beds | spheres | bulk density (kg/m3) | Fn0 per bed (N) | Fn0 mean "
          "(N) | SD | SE | change | SC per bed (kPa) | SC mean (kPa) | SD | SE | change |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    means = {}
    for (name, depth), rows in sorted(seeded.items()):
        means[(name, depth)] = (summary([r["Fn0"] for r in rows]), summary([r["SC"] for r in rows]))
    for (name, depth), rows in sorted(seeded.items()):
        rows.sort(key=lambda r: r["seed"])
        (fm, fsd, fse), (sm, ssd, sse) = means[(name, depth)]
        # The 0.2 m variants against the 0.2 m slice, the 0.4 m ones (width, length) against
        # the 0.4 m slice, the rest (the 0.4 m slice itself too) against the 0.3 m one.
        # A 0.4 m variant with its own probe count (deep_wide2_p4) against the 0.4 m slice with
        # the same probes (deep_p4) when that ran.
        ref = ("shallow" if name.startswith("shallow") else
               "deep" if name.startswith("deep_") else "base")
        probes = re.search(r"_p\d+$", name)
        if ref == "deep" and probes and name != "deep" + probes.group(0) and \
                ("deep" + probes.group(0), depth) in means:
            ref = "deep" + probes.group(0)
        b = means.get((ref, depth))
        dF = dS = ""
        if b and name != ref:
            dF = f"{100 * (fm / b[0][0] - 1):+.1f} %"
            dS = f"{100 * (sm / b[1][0] - 1):+.1f} %"
            if len(rows) > 1 and not math.isnan(b[0][2]):  # the standard error of the change
                dF += f" ± {100 * math.hypot(fse, b[0][2]) / b[0][0]:.1f} %"
                dS += f" ± {100 * math.hypot(sse, b[1][2]) / b[1][0]:.1f} %"
        def known(key):  # the mean over the beds whose files are in OUT
            v = [r[key] for r in rows if r[key] is not None]
            return f"{statistics.fmean(v):.0f}" if v else ""
        def num(x):
            return "" if math.isnan(x) else f"{x:.0f}"
        print(f"| {name} | {depth} | {len(rows)} | {known('spheres')} | {known('density')} | "
              f"{', '.join('%.0f' % r['Fn0'] for r in rows)} | {fm:.0f} | {num(fsd)} | {num(fse)} | "
              f"{dF} | {', '.join('%.0f' % r['SC'] for r in rows)} | {sm:.0f} | {num(ssd)} | "
              f"{num(sse)} | {dS} |")

# Seeded settings that share their roller phase bed for bed (the same Fn0 to the bit: the same
# beds, only the probes differ) are compared bed for bed: the mean and standard error of the
# per-bed change of SC, which leaves the scatter between beds out.
if seeded:
    # (Rows of --earlier carry Fn0 as recorded, to 0.1 N, so theirs pair as well.)
    by_seed = {key: {r["seed"]: r for r in rows} for key, rows in seeded.items()}
    for (name, depth), mine in sorted(by_seed.items()):
        if "_" not in name:
            continue
        # The variant it derives from: deep_p4 on deep, deep_wide2_p4 on deep_wide2.
        other = name[:name.rindex("_")]
        theirs = by_seed.get((other, depth), {})
        seeds = sorted(s for s in mine if s in theirs)
        if not seeds or any(mine[s]["Fn0"] != theirs[s]["Fn0"] for s in seeds):
            continue
        change = [mine[s]["SC"] / theirs[s]["SC"] - 1 for s in seeds]
        mean, sd, se = summary(change)
        se_text = "" if math.isnan(se) else f" ± {100 * se:.1f} %"
        print(f"paired {name} on {other} at h = {depth} mm, {len(seeds)} beds (seeds "
              f"{', '.join(map(str, seeds))}): Fn0 the same; SC per bed "
              f"{', '.join('%+.1f %%' % (100 * c) for c in change)}; mean {100 * mean:+.1f} %"
              f"{se_text}")

# Fn0 by roller phase: a variant that differs from another only in its probes (deep_p4 from
# deep, deep_wide2_p4 from deep_wide2) has the same roller phase, so its beds' Fn0 pool with the
# other's (a bed found in both counts once; its Fn0 must agree to the bit). Each 0.4 m slice's
# pooled Fn0 against the 0.07 m one's, and the same change fitted with the beds' solid
# fraction as a second regressor (Fn0 follows it), over the beds whose files are in OUT.
if seeded:
    import numpy as np

    pooled = {}
    for (name, depth), rows in seeded.items():
        if not name.startswith("deep"):
            continue
        phase = re.sub(r"_p\d+$", "", name)
        beds = pooled.setdefault((phase, depth), {})
        for r in rows:
            old = beds.get(r["seed"])
            if old and old["Fn0"] != r["Fn0"]:
                raise SystemExit(f"{name} seed {r['seed']}: Fn0 {r['Fn0']} differs from "
                                 f"{old['Fn0']} of the same roller phase")
            if not old or (old["phi"] is None and r["phi"] is not None):
                beds[r["seed"]] = r
    for (phase, depth), beds in sorted(pooled.items()):
        ref = pooled.get(("deep", depth))
        if phase == "deep" or not ref:
            continue
        mine, theirs = list(beds.values()), list(ref.values())
        (fm, fsd, fse), (bm, bsd, bse) = (summary([r["Fn0"] for r in x]) for x in (mine, theirs))
        se = "" if math.isnan(fse) else f" ± {100 * math.hypot(fse, bse) / bm:.1f} %"
        print(f"Fn0 by roller phase, {phase} on deep at h = {depth} mm: {len(mine)} beds (seeds "
              f"{', '.join(str(s) for s in sorted(beds))}) {fm:.0f} ± {fse:.0f} N against "
              f"{len(theirs)} beds {bm:.0f} ± {bse:.0f} N: {100 * (fm / bm - 1):+.1f} %{se}")
        known = [(r, 1.0) for r in mine if r["phi"]] + [(r, 0.0) for r in theirs if r["phi"]]
        if sum(x for _, x in known) < 2 or sum(1 - x for _, x in known) < 2:
            continue
        phi = np.array([r["phi"] for r, _ in known])
        y = np.array([r["Fn0"] for r, _ in known])
        x = np.column_stack([np.ones(len(y)), phi - phi.mean(), [v for _, v in known]])
        coef, *_ = np.linalg.lstsq(x, y, rcond=None)
        dof = len(y) - 3
        if dof < 1:
            continue
        resid = y - x @ coef
        cov = np.linalg.inv(x.T @ x) * (resid @ resid) / dof
        base = coef[0]  # the 0.07 m slice at the beds' mean solid fraction
        print(f"  with the solid fraction, over the {len(y)} beds with their files "
              f"({int(sum(v for _, v in known))} and {int(sum(1 - v for _, v in known))}): "
              f"{100 * coef[2] / base:+.1f} % ± {100 * math.sqrt(cov[2, 2]) / base:.1f} %, "
              f"{coef[1] / 1000:.0f} N per 0.001 of solid fraction; mean solid fraction "
              f"{statistics.fmean(r['phi'] for r, v in known if v):.4f} against "
              f"{statistics.fmean(r['phi'] for r, v in known if not v):.4f}")
