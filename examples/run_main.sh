#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The main job: installs what is missing, builds, and pulls the blade through
# the coarse soil on 2 MPI ranks, printing its draught beside the UEE.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOIL_BUILD_DIR:-$root/build}"
bash "$root/src_extension/install_dependencies.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF
cmake --build "$build" -j "$(nproc)"
/usr/bin/python3 "$root/examples/run_tillage.py" --soil coarse --ranks 2 \
  --launcher "$build/liggghts-soil" --blade "$build/src_extension/tools/soil-blade" \
  --uee "$build/calibration/soil-uee" --output-dir "$root/examples/output/coarse_soil" "$@"
