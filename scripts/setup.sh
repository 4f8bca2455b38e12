#!/usr/bin/env bash
# One command for a fresh Debian 12 machine (as root): install the dependencies from Debian's
# archive, build seedbed in Release into build/, and run the main job (a roller pass with probes
# over the small default seedbed), which writes out/quickstart/pass.h5 and its plots.
#   scripts/setup.sh            install + build + main job
#   scripts/setup.sh --no-run   install + build only
set -euo pipefail
cd "$(dirname "$0")/.."
run_job=1
[[ "${1:-}" == "--no-run" ]] && run_job=0

packages=(
  build-essential cmake pkg-config git clang-format
  libbullet-dev libeigen3-dev libceres-dev libhdf5-dev hdf5-tools libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libomp-dev
  libopenmpi-dev openmpi-bin libfuzzylite-dev
  python3 python3-numpy python3-h5py python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
echo "seedbed is built: build/bin/seedbed (try build/bin/seedbed --help)"

if ((run_job)); then
  scripts/quickstart.sh
fi
