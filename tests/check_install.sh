#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# `cmake --install` gives a launcher and a preload library that run from the
# prefix (RPATHs), with the examples beside them. Usage: check_install.sh BUILD_DIR
set -euo pipefail
build="$1"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
deck="$(dirname "$0")/decks/falling_sphere.in"
for needed in bin/liggghts-soil bin/soil-blade bin/soil-uee lib/libliggghts_soil.so \
              lib/libliggghts_soil_preload.so share/liggghts-soil/examples; do
  [[ -e "$prefix/$needed" ]] || { echo "FAILED: $needed not installed"; exit 1; }
done
echo "ok: launcher, tools, libraries and examples installed"
cd "$prefix"
"$prefix/bin/liggghts-soil" -in "$deck" -log none > launcher.out
grep -q "Loop time" launcher.out || { echo "FAILED: installed launcher did not run"; cat launcher.out; exit 1; }
echo "ok: installed launcher runs fix damping/local"
LD_PRELOAD="$prefix/lib/libliggghts_soil_preload.so" /usr/bin/liggghts -in "$deck" -log none > preload.out
grep -q "Loop time" preload.out || { echo "FAILED: installed preload library did not work"; cat preload.out; exit 1; }
echo "ok: installed preload library works in /usr/bin/liggghts"
