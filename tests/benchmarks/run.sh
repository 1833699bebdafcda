#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The benchmarks of the bond hot path and the tillage cut (tests/README.md):
# installs what is missing, builds, makes the bed's data file once, then runs
# every configuration interleaved. Arguments go to run_benchmarks.py
# (--rounds N, --steps N, --only block,bed,push,cut, ...).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${SOIL_BUILD_DIR:-$root/build}"
bash "$root/src_extension/install_dependencies.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" -j "$(nproc)" > /dev/null
mkdir -p "$build/benchmarks"
bed="$build/benchmarks/bed.data"
if [[ ! -f "$bed" ]]; then
  echo "making the bed's data file $bed (pour and settle, a few minutes)"
  (cd "$build/benchmarks" && /usr/bin/liggghts -in "$root/tests/benchmarks/bed_make.in" \
      -var bedData "$bed.tmp" -log none > bed_make.log) && mv "$bed.tmp" "$bed"
fi
exec /usr/bin/python3 "$root/tests/benchmarks/run_benchmarks.py" --launcher "$build/liggghts-soil" \
  --kernel-benchmark "$build/soil-kernel-benchmark" --bed-data "$bed" --cut-cache "$build/benchmarks/bins" \
  --csv "$build/benchmarks/benchmarks.csv" "$@"
