#!/usr/bin/env bash
# Builds what a phone build holds, on Linux (CMake preset minimal-dlopen, into
# build-minimal/): a shared libbanet that opens OpenCL at run time, and banet_devices,
# with OpenCV, Eigen, CLI11 and GoogleTest ruled out of the configure step, so nothing in
# the core library can come to need them. Then checks that neither binary lists libOpenCL
# among its dependencies and that banet_devices finds the device through the run-time
# loader. The Android preset (android-arm64, docs/android.md) differs only by the NDK's
# toolchain file.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset minimal-dlopen
cmake --build --preset minimal-dlopen -j"$(nproc 2>/dev/null || echo 2)"
for binary in build-minimal/lib/libbanet.so build-minimal/bin/banet_devices; do
  if readelf -d "$binary" | grep -q 'NEEDED.*libOpenCL'; then
    echo "build-minimal: $binary links libOpenCL" >&2
    exit 1
  fi
done
export POCL_CACHE_DIR="$PWD/build-minimal/pocl-cache"
build-minimal/bin/banet_devices | tail -n 2
