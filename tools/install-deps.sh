#!/usr/bin/env bash
# Installs everything visatec needs to build, test and run, from Debian 12 packages.
# Idempotent: packages already present are left alone and nothing is downloaded twice.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libopencv-dev libfftw3-dev libyaml-cpp-dev libtbb-dev libspdlog-dev
  catch2 libcli11-dev nlohmann-json3-dev libbenchmark-dev
  povray opencv-doc chromium gnuplot-nox python3
  clang libclang-rt-14-dev  # the fuzz targets (tools/fuzz): clang with libFuzzer and the sanitizers
  pybind11-dev python3-dev python3-numpy python3-opencv python3-matplotlib  # the Python module (python/)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"
