#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Installs the Debian packages this project builds and runs with, if missing.
# Usage (as root): install_dependencies.sh [--with-overlay]
set -euo pipefail
packages=(liggghts libliggghts-dev libvtk9-dev libopenmpi-dev openmpi-bin cmake make g++
          libgtest-dev python3 python3-matplotlib)
if [[ "${1:-}" == "--with-overlay" ]]; then
  packages+=(dpkg-dev libjpeg-dev)
fi
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
# --no-install-recommends: liggghts recommends paraview, which conflicts with
# the python3-vtk9 that libvtk9-dev needs.
apt-get install -y -q --no-install-recommends "${missing[@]}"
