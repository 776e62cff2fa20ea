#!/usr/bin/env bash
# Installs the Debian 12 packages Lumen needs, only those that are missing. As root it runs
# apt-get; otherwise it prints the apt-get line to run and stops with exit code 1.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config ccache
  libvtk9-dev libvtk9-qt-dev libinsighttoolkit5-dev qtbase5-dev libeigen3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libmeshoptimizer-dev libcli11-dev nlohmann-json3-dev
  xvfb xauth libgl1-mesa-dri libx11-dev
  parallel # the CLI tests run an emitted `lumen sweep --emit parallel` file with it
  python3-vtk9 python3-dev python3-pytest # the Python package `lumen` and its tests
  clang-14 libclang-rt-14-dev # the readers' libFuzzer targets (the fuzz preset)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "lumen: all build dependencies are installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "lumen: missing packages: ${missing[*]}" >&2
  echo "lumen: run as root:  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

echo "lumen: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
