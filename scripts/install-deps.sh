#!/usr/bin/env bash
# Installs, from Debian 12's packages only, everything sagmill needs to build, test,
# benchmark and plot. Idempotent: packages already present are left as they are.
# Run as root (or with sudo). Optional extras (the API documentation's doxygen) are
# installed when the package archive has them; without them everything else still works.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libbullet-dev libsundials-dev libnlopt-dev libnlopt-cxx-dev libassimp-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libboost-math-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-dev python3-pytest pybind11-dev
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev libomp-14-dev
)
optional=(doxygen)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

missing=()
for p in "${packages[@]}"; do
  if ! installed "$p"; then missing+=("$p"); fi
done
missing_optional=()
for p in "${optional[@]}"; do
  if ! installed "$p"; then missing_optional+=("$p"); fi
done
if ((${#missing[@]} == 0 && ${#missing_optional[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages (and ${#optional[@]} optional) already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
# Only optional packages missing: an unreachable archive is not an error.
$SUDO apt-get update -qq || ((${#missing[@]} == 0))
if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ((${#missing_optional[@]} > 0)); then
  echo "install-deps: installing optional ${missing_optional[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    "${missing_optional[@]}" || echo "install-deps: optional ${missing_optional[*]} not installed (no API docs)"
fi
