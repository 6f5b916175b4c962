#!/usr/bin/env bash
# Installs every Debian package libdomo needs to build, test and benchmark.
# This file is the only place the list lives. Idempotent and non-interactive.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config ccache git
  # core numerics
  libeigen3-dev
  # vision (faces use the Haar cascades shipped in opencv-data)
  libopencv-dev opencv-data
  # tip MLE and optimisation
  libceres-dev libnlopt-cxx-dev
  # robot description and collision
  liburdfdom-dev libfcl-dev
  # simulation (CPU offscreen rendering through OSMesa)
  libmujoco-dev libosmesa6-dev
  # Slate ports across processes (optional: without it domo::ports has no DDS transport; idlc is in -tools)
  cyclonedds-dev cyclonedds-tools
  # scenario and parameter files
  nlohmann-json3-dev
  # speech
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us libespeak-ng-dev espeak-ng-data
  # tests and benchmarks (KDL is a benchmark-only peer)
  googletest libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  # the example programs' command lines
  libcli11-dev
  # the code style check (CTest test `format`, -DDOMO_CHECK_FORMAT=ON)
  clang-format
  # the libFuzzer targets over the loaders (the fuzz preset, tools/fuzz.sh, CTest test `fuzz.loaders`)
  clang libclang-rt-14-dev
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
