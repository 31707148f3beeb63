#!/usr/bin/env bash
# Installs every Debian package fleetform needs (build, tests, figures, browser test).
# Idempotent: does nothing when all packages are already present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev
  libpng-dev libnetpbm-dev
  libplplot-dev plplot-driver-cairo libcairo2-dev
  ffmpeg
  chromium
  pybind11-dev python3-dev python3-numpy python3-pytest python3-pandas python3-matplotlib
  python3-mypy
  python3-venv python3-setuptools python3-pip python3-wheel
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  cyclonedds-dev cyclonedds-tools
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "fleetform setup: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
