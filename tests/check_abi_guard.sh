#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The ABI guard must stop a configure whose preprocessor flags give LIGGGHTS
# classes another layout than Debian's library has: a real flag (24 bytes more
# in FixWallGran) and the probe's self-test of 1 byte more in every class,
# which malloc's 16-byte rounding would hide. Usage: check_abi_guard.sh SOURCE_DIR
set -u
source_dir="$1"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for flag in SUPERQUADRIC_ACTIVE_FLAG SOIL_ABI_SELF_TEST_EXTRA_BYTES=1; do
  if cmake -S "$source_dir" -B "$scratch/$flag" -DBUILD_TESTING=OFF \
       -DSOIL_ABI_EXTRA_DEFINITIONS="$flag" >"$scratch/$flag.log" 2>&1; then
    echo "FAILED: configure with $flag succeeded; the ABI guard did not stop it"
    exit 1
  fi
  if ! grep -q "ABI guard" "$scratch/$flag.log" || ! grep -q "MISMATCH" "$scratch/$flag.log"; then
    echo "FAILED: configure with $flag failed without the ABI guard's message:"
    tail -30 "$scratch/$flag.log"
    exit 1
  fi
  echo "ok: configure with $flag stopped by the ABI guard:"
  grep -E "MISMATCH" "$scratch/$flag.log"
done
