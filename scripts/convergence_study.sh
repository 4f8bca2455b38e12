#!/usr/bin/env bash
# The convergence study of docs/convergence.md, at v = 1.0 m/s and h = 40 (and 100) mm: the
# 0.3 m slice (`base`: configs/slice.yaml at 0.8 x 0.07 m and 7 probes, with 0.3 m of soil, the
# default until the study moved it to the paper's 0.4 m and its probes to four) against a
# deeper and a shallower one and, at that shallower depth (0.2 m), a wider, a longer slice, a
# smaller time step and another random bed; and the same slices with the paper's 19 probes,
# which stand too close together in a slice. Writes out/convergence/ and prints the table.
#   scripts/convergence_study.sh [--threads N]
# Environment: DEPTHS (default "40 100"), VARIANTS (default: all, cheapest first), SEEDBED (the
# binary, default build/bin/seedbed), OUT (default out/convergence), SEEDS (default none: one bed
# per variant, of the config's seed; else each variant once per seed, as VARIANT_sN with
# --set seed=N). Finished passes are skipped; an interrupted bed resumes from its checkpoint.
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${2:-0}
seedbed=${SEEDBED:-build/bin/seedbed}
depths=${DEPTHS:-40 100}
out=${OUT:-out/convergence}
mkdir -p "$out"
# Every variant names its depth and its probe count, and runs on 0.8 m of travel unless it sets
# its own length (the default until the length result made it the paper's 3 m), so that a
# variant stays the same slice whatever the default (a later --set of the same key wins).
l08="--set bed.length_m=0.8"
# ... and without the active zone unless it asks for one (scenario/active_zone.h).
nozone="--set active_zone.enabled=false"
p7="--set probes.count=7"
p19="--set probes.count=19"
shallow="--set bed.depth_m=0.2 $p7"
d03="--set bed.depth_m=0.3 $p7"
zone() {  # behind ahead probe_reach [m]
  echo "--set active_zone.enabled=true --set active_zone.roller_behind_m=$1 --set active_zone.roller_ahead_m=$2 --set active_zone.probe_reach_m=$3"
}
declare -A variants=(
  [base]="$d03"
  [shallow]="$shallow"
  [shallow_wide2]="$shallow --set bed.width_m=0.14"
  [shallow_long]="$shallow --set bed.length_m=1.2"
  [shallow_wide]="$shallow --set bed.width_m=0.105"
  # Another pluviation of the 0.2 m bed: the scatter between bed realisations.
  [shallow_seed2]="$shallow --set seed=2"
  [base_dt2]="$d03 --set time_step.steps_per_contact=40"
  [base_dt4]="$d03 --set time_step.steps_per_contact=80"
  [base_dt_rayleigh]="$d03 --set time_step.steps_per_contact=10"
  [base_seed2]="$d03 --set seed=2"
  [base_probe_dt]="$d03 --set probes.time_step=probe_speed"
  [shallow_probe_dt]="$shallow --set probes.time_step=probe_speed"
  [shallow_long_probe_dt]="$shallow --set bed.length_m=1.2 --set probes.time_step=probe_speed"
  # The same pass with the roller starting 1 um further back: another realisation of the
  # chaotic pass, which measures the scatter of Fn0 and SC at fixed settings.
  [base_approach1um]="$d03 --set roller.approach_m=0.020001"
  # The paper's bin depth: the default slice since the depth result (docs/convergence.md).
  [deep]="--set bed.depth_m=0.4 $p7"
  # The width and the length on the 0.4 m slice, compared on many beds (seeds) with `deep`.
  [deep_wide2]="--set bed.depth_m=0.4 --set bed.width_m=0.14 $p7"
  [deep_long]="--set bed.depth_m=0.4 --set bed.length_m=1.2 $p7"
  # Four probes instead of seven on the 0.4 m beds: the probes stand at least 70 mm (their own
  # periodic images) apart instead of 57 mm; seven on the twice-as-wide slice stand 83 mm apart.
  [deep_p4]="--set bed.depth_m=0.4 --set probes.count=4"
  [deep_wide2_p4]="--set bed.depth_m=0.4 --set bed.width_m=0.14 --set probes.count=4"
  [deep_long_p4]="--set bed.depth_m=0.4 --set bed.length_m=1.2 --set probes.count=4"
  [deep_long2_p4]="--set bed.depth_m=0.4 --set bed.length_m=1.6 --set probes.count=4"
  # The paper's bin length (3 m), and on the same bed the roller stopping 0.6 m instead of one
  # diameter from the far wall, to separate the travel from the wall ahead.
  [deep_long3_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4"
  [deep_long3_gap_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4 --set roller.exit_gap_m=0.6"
  # The paper's 19 probes on the 3 m slice, where they stand 105 mm apart along the track.
  [deep_long3_p19]="--set bed.depth_m=0.4 --set bed.length_m=3.0 $p19"
  # The active zone (scenario/active_zone.h) on the 3 m slice: soil held from 0.5 m behind the
  # roller's axis and from 0.5, 0.8 or 1.2 m ahead of it, and 0.1 m from the probes.
  [deep_long3_zone5_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4 $(zone 0.5 0.5 0.1)"
  [deep_long3_zone8_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4 $(zone 0.5 0.8 0.1)"
  [deep_long3_zone12_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4 $(zone 0.5 1.2 0.1)"
  # ... and the default's 0.8 m ahead with 1.0 m behind, or with 0.2 m round the probes.
  [deep_long3_zone8b10_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4 $(zone 1.0 0.8 0.1)"
  [deep_long3_zone8r20_p4]="--set bed.depth_m=0.4 --set bed.length_m=3.0 --set probes.count=4 $(zone 0.5 0.8 0.2)"
  [base_p19]="$d03 $p19"
  [shallow_p19]="$shallow $p19"
  [shallow_dt2_p19]="$shallow $p19 --set time_step.steps_per_contact=40"
  [shallow_seed2_p19]="$shallow $p19 --set seed=2"
  [shallow_wide_p19]="$shallow $p19 --set bed.width_m=0.105"
  [shallow_wide2_p19]="$shallow $p19 --set bed.width_m=0.14"
)
# The bed of each variant (the probes and the time step of a pass do not change the bed).
declare -A bed_of=([base_p19]=base [base_dt2]=base [base_dt4]=base [base_dt_rayleigh]=base [base_probe_dt]=base
                   [base_approach1um]=base [shallow_probe_dt]=shallow
                   [shallow_long_probe_dt]=shallow_long [shallow_p19]=shallow [shallow_dt2_p19]=shallow
                   [shallow_seed2_p19]=shallow_seed2 [shallow_wide_p19]=shallow_wide
                   [shallow_wide2_p19]=shallow_wide2 [deep_p4]=deep
                   [deep_wide2_p4]=deep_wide2 [deep_long_p4]=deep_long
                   [deep_long2_p4]=deep_long2 [deep_long3_p4]=deep_long3
                   [deep_long3_gap_p4]=deep_long3 [deep_long3_p19]=deep_long3
                   [deep_long3_zone5_p4]=deep_long3 [deep_long3_zone8_p4]=deep_long3
                   [deep_long3_zone12_p4]=deep_long3 [deep_long3_zone8b10_p4]=deep_long3
                   [deep_long3_zone8r20_p4]=deep_long3)
done_pass() {
  [[ -f "$1" ]] && /usr/bin/python3 -c "import h5py,sys; sys.exit(0 if 'compaction' in h5py.File('$1','r') else 1)"
}
all="shallow shallow_p19 shallow_dt2_p19 base base_p19 shallow_seed2_p19 shallow_wide_p19"
all="$all shallow_wide2 shallow_wide2_p19 shallow_long shallow_wide shallow_seed2 base_dt2 base_dt_rayleigh"
all="$all base_probe_dt shallow_probe_dt shallow_long_probe_dt base_approach1um deep base_seed2"
for name in ${VARIANTS:-$all}; do
  for seed in ${SEEDS:-none}; do
    args="$l08 $nozone ${variants[$name]}"
    suffix=""
    if [[ $seed != none ]]; then
      args="$args --set seed=$seed"
      suffix="_s$seed"
    fi
    bed="$out/${bed_of[$name]:-$name}$suffix.bed.h5"
    resume=""
    [[ -f "${bed%.h5}.run.checkpoint.h5" ]] && resume="--resume"
    [[ -f "$bed" ]] || $seedbed bed configs/slice.yaml $args --threads "$threads" --out "$bed" $resume
    for depth in $depths; do
      pass="$out/$name$suffix.h$depth.h5"
      done_pass "$pass" && continue
      $seedbed compact configs/slice.yaml $args --bed "$bed" \
        --speed 1.0 --depth "$depth" --threads "$threads" --out "$pass"
    done
  done
done
/usr/bin/python3 scripts/convergence_table.py "$out"
