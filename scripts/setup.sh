#!/usr/bin/env bash
# Installs monovbi's build and plot dependencies from Debian 12 packages.
# Idempotent: does nothing (no apt-get call at all) when every package is present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build clang
  libsundials-dev libsuitesparse-dev libeigen3-dev libspectra-dev libfmt-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy pybind11-dev python3-dev
  openmpi-bin libopenmpi-dev
  libhdf5-dev python3-h5py
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
