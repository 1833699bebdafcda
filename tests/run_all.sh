#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Installs what is missing, builds, and runs the whole test suite.
# SOIL_TEST_OVERLAY=1 also builds LIGGGHTS from Debian's source with
# src_extension compiled in and runs every deck test through it (minutes).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SOIL_BUILD_DIR:-$root/build}"
overlay="${SOIL_TEST_OVERLAY:-0}"

configure=(-DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON)
if [[ "$overlay" == 1 ]]; then
  bash "$root/src_extension/install_dependencies.sh" --with-tests --with-overlay
  source_dir="$(bash "$root/src_extension/cmake/fetch_liggghts_source.sh" "$build/liggghts-source")"
  configure+=(-DLIGGGHTS_SOURCE_DIR="$source_dir")
else
  bash "$root/src_extension/install_dependencies.sh" --with-tests
fi
cmake -S "$root" -B "$build" "${configure[@]}"
cmake --build "$build" -j "$(nproc)"
cd "$build"
ctest --output-on-failure -j "${SOIL_TEST_JOBS:-2}"
