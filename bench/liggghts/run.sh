#!/bin/sh
# LIGGGHTS 3.8 on bench scene (a), Hertz and EEPA (edinburgh), 1 and 2 MPI ranks, REPEATS times
# each (default 3), from the
# repository root; prints the sphere-steps per second of every timed run (20 000 x 2000 / Loop time).
#   apt-get install liggghts       (Debian 12: liggghts 3.8.0 with Open MPI)
#   bench/liggghts/run.sh [REPEATS]
set -e
REPEATS=${1:-3}
OUT=out/liggghts
mkdir -p $OUT
HERE=$(cd "$(dirname "$0")" && pwd)
/usr/bin/python3 $HERE/csv_to_data.py bench/data/bed20k_spheres.csv $OUT/bed20k.data
# hertz at dt 5e-5 (bench/bed20k_hertz.yaml), edinburgh (EEPA) at 1e-5 (bench/bed20k_eepa.yaml)
for case in "hertz 5e-5" "edinburgh 1e-5"; do
  set -- $case
  model=$1 dt=$2
  for np in 1 2; do
    for k in $(seq 1 $REPEATS); do
      log=$OUT/bed20k_${model}_np${np}_$k.log
      mpirun --allow-run-as-root -np $np liggghts -in $HERE/in.bed20k \
        -var here $HERE -var data $OUT/bed20k.data -var model $model -var dt $dt \
        -log $log -screen none
      awk -v np=$np -v m=$model '/TIMED_RUN_BEGIN/ {t = 1} t && /^Loop time of/ {
        printf "liggghts %s, %d rank(s): %.3g sphere-steps/s (Loop time %s s)\n", m, np, 20000 * 2000 / $4, $4; exit }' $log
    done
  done
done
