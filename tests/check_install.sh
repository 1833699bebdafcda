#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# `cmake --install` gives a launcher and a preload library that run from the
# prefix (RPATHs), with the examples beside them.
# Usage: check_install.sh BUILD_DIR BINDIR LIBDIR DATADIR STOCK_LIGGGHTS
# (the GNUInstallDirs destinations relative to the prefix, and Debian's liggghts).
set -euo pipefail
build="$1" bindir="$2" libdir="$3" datadir="$4" stock="$5"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
deck="$(dirname "$0")/decks/falling_sphere.in"
for needed in "$bindir/liggghts-soil" "$bindir/soil-blade" "$bindir/soil-uee" \
              "$libdir/libliggghts_soil.so" "$libdir/libliggghts_soil_preload.so" \
              "$datadir/liggghts-soil/examples"; do
  [[ -e "$prefix/$needed" ]] || { echo "FAILED: $needed not installed"; exit 1; }
done
echo "ok: launcher, tools, libraries and examples installed"
cd "$prefix"
"$prefix/$bindir/liggghts-soil" -in "$deck" -log none > launcher.out
grep -q "Loop time" launcher.out || { echo "FAILED: installed launcher did not run"; cat launcher.out; exit 1; }
echo "ok: installed launcher runs fix damping/local"
LD_PRELOAD="$prefix/$libdir/libliggghts_soil_preload.so" "$stock" -in "$deck" -log none > preload.out
grep -q "Loop time" preload.out || { echo "FAILED: installed preload library did not work"; cat preload.out; exit 1; }
echo "ok: installed preload library works in $stock"
