#!/usr/bin/env bash
# The main job: a small default seedbed made by pluviation, one roller pass with probes over it
# (v = 1.0 m/s, h = 40 mm), and the paper's Fig. 6 (Fn(t) with the full-contact window) and
# Fig. 8 (probe force) as PNG files. About two minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/quickstart
mkdir -p "$out"
build/bin/seedbed bed configs/quickstart.yaml --out "$out/bed.h5"
build/bin/seedbed compact configs/quickstart.yaml --bed "$out/bed.h5" --speed 1.0 --depth 40 \
  --out "$out/pass.h5" --plot "$out"
echo "main job done: $out/pass.h5 (open $out/pass.xdmf in ParaView), plots: $out/*.png"
