#!/usr/bin/env bash
# The convergence study of docs/convergence.md: the default slice (configs/slice.yaml) against a
# wider, a longer and a deeper slice, a smaller time step and another random bed, each at
# v = 1.0 m/s and h = 40 and 100 mm. Writes out/convergence/ and prints the table.
#   scripts/convergence_study.sh [--threads N]
# Environment: DEPTHS (default "40 100"), SEEDBED (the binary, default build/bin/seedbed).
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${2:-0}
seedbed=${SEEDBED:-build/bin/seedbed}
depths=${DEPTHS:-40 100}
out=out/convergence
mkdir -p "$out"
declare -A variants=(
  [base]=""
  [dt2]="--set time_step.steps_per_contact=40"
  [seed2]="--set seed=2"
  [wide]="--set bed.width_m=0.105"
  [long]="--set bed.length_m=1.2"
  [deep]="--set bed.depth_m=0.3"
)
done_pass() {
  [[ -f "$1" ]] && /usr/bin/python3 -c "import h5py,sys; sys.exit(0 if 'compaction' in h5py.File('$1','r') else 1)"
}
# Cheapest first: the time step reuses the base bed.
for name in base dt2 seed2 wide long deep; do
  bed="$out/$name.bed.h5"
  [[ $name == dt2 ]] && bed="$out/base.bed.h5"
  [[ -f "$bed" ]] || $seedbed bed configs/slice.yaml ${variants[$name]} --threads "$threads" --out "$bed"
  for depth in $depths; do
    pass="$out/$name.h$depth.h5"
    done_pass "$pass" && continue
    $seedbed compact configs/slice.yaml ${variants[$name]} --bed "$bed" \
      --speed 1.0 --depth "$depth" --threads "$threads" --out "$pass"
  done
done
/usr/bin/python3 scripts/convergence_table.py "$out"
