#!/usr/bin/env bash
# Installs the Debian packages granforce needs (only those missing), then configures and builds.
# Idempotent; runs as root (or with sudo) on a fresh Debian 12 machine.
#   scripts/setup.sh [BUILD_DIR] [extra cmake args...]
# TARGETS="a b" builds only those targets.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}
shift || true

PACKAGES=(build-essential cmake pkg-config git
  libgsl-dev libeigen3-dev libboost-random-dev libboost-math-dev libceres-dev catch2
  libfftw3-dev libomp-dev libcli11-dev nlohmann-json3-dev gnuplot-nox
  python3-dev pybind11-dev python3-numpy python3-pytest)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >&2
if [ -n "${TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$BUILD_DIR" -j "$(nproc)" --target $TARGETS >&2
else
  cmake --build "$BUILD_DIR" -j "$(nproc)" >&2
fi
