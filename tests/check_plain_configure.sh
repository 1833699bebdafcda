#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The README's plain build configures without GoogleTest: GTest made unfindable,
# no -DBUILD_TESTING, the configure must succeed and leave the tests out.
# Usage: check_plain_configure.sh SOURCE_DIR
set -u
source_dir="$1"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
if ! cmake -S "$source_dir" -B "$scratch/build" -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON \
     >"$scratch/configure.log" 2>&1; then
  echo "FAILED: the plain configure needs GoogleTest:"
  tail -20 "$scratch/configure.log"
  exit 1
fi
grep -q "^BUILD_TESTING:BOOL=OFF" "$scratch/build/CMakeCache.txt" ||
  { echo "FAILED: BUILD_TESTING is not OFF by default"; exit 1; }
[[ ! -e "$scratch/build/tests" ]] || { echo "FAILED: the tests were configured"; exit 1; }
grep -q "^CMAKE_BUILD_TYPE:STRING=Release" "$scratch/build/CMakeCache.txt" ||
  { echo "FAILED: the default build type is not Release"; exit 1; }
echo "ok: configured without GoogleTest, tests left out, build type Release"
