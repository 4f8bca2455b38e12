#!/bin/sh
# The engine benchmark of bench/README.md in one sitting: seedbed on bench scenes (a) (linear,
# Hertz-Mindlin, EEPA) and (b) (clumps, linear) with 1 and 2 threads, then LIGGGHTS 3.8 on scene
# (a) with 1 and 2 MPI ranks (bench/liggghts/run.sh), REPEATS times each (default 3). Prints one
# summary line per run (sphere-steps per second, stage shares, bytes per sphere); logs go to
# out/bench/.
#   bench/side_by_side.sh [REPEATS]        (from the repository root, after scripts/setup.sh)
set -e
REPEATS=${1:-3}
OUT=out/bench
mkdir -p $OUT
for scene in linear hertz eepa clumps; do
  [ $scene = clumps ] && [ ! -f bench/data/bed_clumps.csv ] && {
    echo "bench/data/bed_clumps.csv is missing: run bench/make_clump_bed.sh first"; continue; }
  for threads in 1 2; do
    for k in $(seq 1 $REPEATS); do
      log=$OUT/bed20k_${scene}_t${threads}_$k.log
      build/bin/seedbed run bench/bed20k_$scene.yaml --threads $threads \
        --set output.file=$OUT/bed20k_${scene}_t${threads}_$k.h5 > $log 2>&1
      echo "seedbed $scene, $threads thread(s): $(grep 'sphere-steps/s' $log | tail -1)"
    done
  done
done
if command -v liggghts > /dev/null; then
  bench/liggghts/run.sh $REPEATS
else
  echo "liggghts is not installed (apt-get install liggghts): no side-by-side"
fi
