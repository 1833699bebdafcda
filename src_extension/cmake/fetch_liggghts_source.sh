#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
#
# fetch_liggghts_source.sh DEST
#
# Obtains the LIGGGHTS-PUBLIC 3.8.0 source tree through apt (Debian's
# liggghts source package, nothing else is downloaded), unpacks it under DEST
# and prints the path of the tree, for -DLIGGGHTS_SOURCE_DIR=<that path>.
#
# The tree is the pristine upstream one (Debian's .orig tarball) without the
# Debian packaging patches: it is what users of LIGGGHTS-PUBLIC have, and the
# overlay build applies the only fixes g++ 12 needs by itself.
set -euo pipefail

dest=${1:?usage: $0 DEST}
package=liggghts
want_version=3.8.0

die() { echo "fetch_liggghts_source.sh: $*" >&2; exit 1; }

# A tree left by an earlier run: nothing to do, and no root needed.
find_tree() {
  local marker
  for marker in "$dest"/*/src/version_liggghts.txt; do
    if [ -f "$marker" ] && [ "$(cat "$marker")" = "$want_version" ]; then
      dirname "$(dirname "$marker")"
      return 0
    fi
  done
  return 1
}

if tree=$(find_tree); then
  echo "$tree"
  exit 0
fi

[ "$(id -u)" -eq 0 ] || die "run as root: apt needs to add a deb-src entry and update"
export DEBIAN_FRONTEND=noninteractive

# "500 <uri> <suite>/<component> <arch> Packages" of the archive that offers
# the binary package; this is where the matching source package lives too.
archive_line() {
  apt-cache policy "$package" 2>/dev/null |
    awk '$1 ~ /^[0-9]+$/ && $NF == "Packages" && $3 ~ /\// { print $2, $3; exit }'
}

# The keyring that the existing entry for <uri> uses, from deb822 files
# (Signed-By:) or one-line files ([signed-by=...]).
signed_by_for() {
  local uri=${1%/} f deb822=() one_line=()
  for f in /etc/apt/sources.list.d/*.sources; do [ -f "$f" ] && deb822+=("$f"); done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do [ -f "$f" ] && one_line+=("$f"); done
  if [ ${#deb822[@]} -gt 0 ]; then
    awk -v uri="$uri" '
      BEGIN { RS = ""; FS = "\n" }
      {
        match_uri = 0; key = ""
        for (i = 1; i <= NF; i++) {
          if ($i ~ /^URIs:/) {
            n = split(substr($i, 6), u, /[ \t]+/)
            for (j = 1; j <= n; j++) { sub(/\/$/, "", u[j]); if (u[j] == uri) match_uri = 1 }
          }
          if ($i ~ /^Signed-By:[ \t]*[^ \t]/) { key = $i; sub(/^Signed-By:[ \t]*/, "", key) }
        }
        if (match_uri && key != "") { print key; exit }
      }' "${deb822[@]}"
  fi
  if [ ${#one_line[@]} -gt 0 ]; then
    awk -v uri="$uri" '
      $1 == "deb" && $2 ~ /^\[/ {
        opts = ""; i = 2
        while (i <= NF && $i !~ /\]$/) { opts = opts " " $i; i++ }
        opts = opts " " $i; u = $(i + 1); sub(/\/$/, "", u)
        if (u == uri && match(opts, /signed-by=[^ \]]+/)) {
          print substr(opts, RSTART + 10, RLENGTH - 10); exit
        }
      }' "${one_line[@]}"
  fi
}

has_source() {
  apt-cache showsrc "$package" 2>/dev/null | grep -q "^Version: $want_version"
}

if ! has_source; then
  line=$(archive_line)
  if [ -z "$line" ]; then
    apt-get update >&2
    line=$(archive_line)
  fi
  [ -n "$line" ] || die "no apt archive offers the $package package"
  read -r uri suite_component <<<"$line"
  key=$(signed_by_for "$uri" | head -n 1)
  list=/etc/apt/sources.list.d/liggghts-source.sources
  {
    echo "# Added by fetch_liggghts_source.sh: the source of $package, from the archive that ships it."
    echo "Types: deb-src"
    echo "URIs: $uri"
    echo "Suites: ${suite_component%%/*}"
    echo "Components: ${suite_component#*/}"
    if [ -n "$key" ]; then echo "Signed-By: $key"; fi
  } >"$list"
  echo "fetch_liggghts_source.sh: wrote $list" >&2
  apt-get update >&2
  has_source || die "apt offers no $package $want_version source package"
fi

command -v xz >/dev/null || apt-get install -y --no-install-recommends xz-utils >&2

# Only the upstream tarball: the Debian patch set is not needed (and not every
# mirror serves it), and apt has checked the tarball against the signed index.
mkdir -p "$dest"
cd "$dest"
apt-get source --download-only --tar-only "$package" >&2
tarball=$(ls "${package}_${want_version}"*.orig.tar.* 2>/dev/null | head -n 1)
[ -n "$tarball" ] || die "apt did not download the $package $want_version tarball"
tar -xf "$tarball"
find_tree || die "$tarball did not unpack to a LIGGGHTS $want_version tree"
