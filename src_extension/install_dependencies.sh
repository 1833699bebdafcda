#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Installs the Debian packages this project builds and runs with, if missing.
# Usage (as root): install_dependencies.sh [--with-tests] [--with-overlay]
#   (none)          build the plugin and tools, run the examples
#   --with-tests    also GoogleTest and VTK's Python modules (the deck tests read VTK files)
#   --with-overlay  also what the source-overlay LIGGGHTS needs (dpkg-dev, VTK and libjpeg headers)
set -euo pipefail
packages=(liggghts libliggghts-dev libopenmpi-dev openmpi-bin cmake make g++ python3
          python3-matplotlib)
for option in "$@"; do
  case "$option" in
    --with-tests) packages+=(libgtest-dev python3-vtk9) ;;
    --with-overlay) packages+=(dpkg-dev libvtk9-dev libjpeg-dev) ;;
    *) echo "install_dependencies.sh: unknown option '$option' (valid: --with-tests, --with-overlay)" >&2
       exit 2 ;;
  esac
done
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
# --no-install-recommends: liggghts recommends paraview, which conflicts with python3-vtk9.
apt-get install -y -q --no-install-recommends "${missing[@]}"
