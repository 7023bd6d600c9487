#!/usr/bin/env bash
# Installs, from Debian 12's packages only, everything sagmill needs to build, test,
# benchmark and plot. Idempotent: packages already present are left as they are.
# Run as root (or with sudo).
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libbullet-dev libsundials-dev libnlopt-dev libnlopt-cxx-dev libassimp-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libboost-math-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
