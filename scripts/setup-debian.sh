#!/usr/bin/env bash
# Installs what BANet-CL needs to build and test on Debian 12 (skips what is present).
# Usage: scripts/setup-debian.sh   (as root, or with sudo available)
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers clinfo  # OpenCL on the CPU via PoCL
  mesa-opencl-icd                                           # tests on rusticl (label rusticl)
  oclgrind                                                  # kernel checks (label oclgrind)
  libeigen3-dev                                             # CPU reference operators
  libgtest-dev                                              # unit tests
  nlohmann-json3-dev                                        # model headers (safetensors)
  libcli11-dev                                              # the tools' command lines (CLI11)
  libopencv-dev                                             # banet_stereo: image files
  opencv-doc                                                # the demo's Aloe stereo pair
  clang libclang-rt-14-dev                                  # fuzz targets (libFuzzer)
  clang-format                                              # the style test (label style)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup-debian: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
