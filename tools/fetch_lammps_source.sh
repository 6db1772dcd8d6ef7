#!/bin/bash
# Cache the LAMMPS source tree (src/, unittest/, examples/plugins, cmake/) of the Debian
# source package that matches the installed liblammps, into DEST (default build/_deps/lammps-src).
# Needs root for the deb-src entry and apt-get update. Never commit what it fetches.
set -euo pipefail
dest=${1:-build/_deps/lammps-src}
if [[ -f $dest/src/fix_neigh_history.h ]]; then exit 0; fi
mkdir -p "$dest"
SUDO=
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "fetch_lammps_source: needs root or sudo (deb-src entry, apt-get update)" >&2; exit 1; }
  SUDO=sudo
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if ! ls /etc/apt/sources.list.d/*.sources 2>/dev/null | xargs -r grep -q '^Types: deb-src' ; then
  if [[ -f /etc/apt/sources.list.d/debian.sources ]]; then
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources \
      | $SUDO tee /etc/apt/sources.list.d/cfddem-deb-src.sources >/dev/null
  else
    sed -n 's/^deb /deb-src /p' /etc/apt/sources.list | $SUDO tee /etc/apt/sources.list.d/cfddem-deb-src.list >/dev/null
  fi
  $SUDO apt-get update -qq
fi
version=$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null || true)
cd "$work"
if [[ -n $version ]]; then
  apt-get source --download-only "lammps=$version" >/dev/null 2>&1 || apt-get source --download-only lammps >/dev/null
else
  apt-get source --download-only lammps >/dev/null
fi
orig=$(ls lammps_*.orig.tar.* | head -1)
tar xf "$orig" --wildcards '*/src/*' '*/unittest/*' '*/examples/plugins/*' '*/cmake/*' 2>/dev/null || true
top=$(ls -d lammps-*/ | head -1)
cp -a "$top"/. "$dest"/
test -f "$dest/src/fix_neigh_history.h"
echo "cfddem: LAMMPS sources ($orig) cached in $dest"
