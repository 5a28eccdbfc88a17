#!/usr/bin/env bash
# install-deps.sh - installs the Debian packages that building, testing and
# the main job need; does nothing when they are all there already.
set -euo pipefail

# Open MPI is the default MPI; MPICH is for the test command's third build
# (Debian's alternatives keep Open MPI the default with both installed).
packages=(cmake gcc clang make libopenmpi-dev openmpi-bin mpich libmpich-dev
          libopenexr-dev openexr libpng-dev gnuplot-nox libsimgrid-dev)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps.sh: not a Debian system; please install: ${missing[*]}" >&2
  exit 1
fi

sudo=()
if [ "$(id -u)" -ne 0 ]; then
  sudo=(sudo)
fi
echo "install-deps.sh: installing ${missing[*]}"
"${sudo[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y "${missing[@]}"
