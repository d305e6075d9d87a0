#!/usr/bin/env bash
# Installs the Debian packages alhazen needs to build and test.
# Usage: scripts/install-deps.sh [--fuzz]   (run as root, or with sudo available)
set -euo pipefail
pkgs=(cmake g++ make pkg-config ccache libcgal-dev libgmp-dev libmpfr-dev libboost-test-dev
      libcli11-dev libfast-float-dev libdragonbox-dev libxxhash-dev xxhash libhwy-dev
      python3-dev pybind11-dev python3-numpy python3-pytest python3-dask python3-distributed python3-pandas)
if [[ "${1:-}" == "--fuzz" ]]; then pkgs+=(clang libclang-rt-14-dev); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})) || [[ "${CI:-}" == "true" ]]; then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${pkgs[@]}"
fi
