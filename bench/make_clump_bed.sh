#!/bin/sh
# Makes bench/data/bed_clumps.csv, the settled clump bed of bench scene (b), with `seedbed run`
# and bench/settle_clumps.yaml: four stages each rain 2 630 clumps from a 0.56 m deep jittered
# lattice (17 layers of 18 x 9) just above the bed of the previous stage and let them settle
# for 0.6 s; a last stage settles the whole bed for 0.5 s more. Between stages the checkpoint
# of the run is exported with seedbed_checkpoint_to_csv and imported by the next one. A stage
# whose CSV exists is not run again, so an interrupted script continues where it stopped.
#   bench/make_clump_bed.sh [BUILD_DIR]      (from the repository root; default BUILD_DIR=build)
set -e
BUILD=${1:-build}
SEEDBED=$BUILD/bin/seedbed
EXPORT=$BUILD/bin/seedbed_checkpoint_to_csv
OUT=out/settle
mkdir -p $OUT
prev=""
for stage in 1 2 3 4; do
  if [ -f $OUT/stage$stage.csv ]; then
    prev=$OUT/stage$stage.csv
    continue
  fi
  if [ -n "$prev" ]; then
    # Top of the previous bed: its highest clump centre plus 30 mm (a clump reaches 16 mm from
    # its centre; the lattice puts generated centres at least 13 mm above the region floor).
    top=$(awk -F, '!/^#/ && $1 != "x_m" && $3 > z {z = $3} END {printf "%.4f", z + 0.030}' $prev)
    import="particles.import={file: $prev, format: clumps}"
  else
    top=0.005
    import="particles.material=soil"
  fi
  hi=$(awk -v t=$top 'BEGIN {printf "%.4f", t + 0.560}')
  $SEEDBED -q run bench/settle_clumps.yaml --set "$import" \
    --set "particles.generate.min=[0.0, 0.0, $top]" --set "particles.generate.max=[0.60, 0.30, $hi]" \
    --set output.file=$OUT/stage$stage.h5 --set seed=$((10 + stage))
  $EXPORT $OUT/stage$stage.checkpoint.h5 $OUT/stage$stage.csv
  prev=$OUT/stage$stage.csv
done
$SEEDBED -q run bench/settle_clumps.yaml --set "particles={import: {file: $prev, format: clumps}}" \
  --set run.duration_s=0.5 --set output.checkpoint_interval_s=0.5 --set output.file=$OUT/final.h5
mkdir -p bench/data
$EXPORT $OUT/final.checkpoint.h5 bench/data/bed_clumps.csv
