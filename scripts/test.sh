#!/usr/bin/env bash
# Builds (scripts/build.sh) and runs the whole test suite on the default OpenCL device
# (PoCL's CPU device on a machine without a GPU; BANET_DEVICE picks another).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -R Conv2d]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# PoCL caches compiled kernels here instead of ~/.cache/pocl (CMake also sets it per test).
export POCL_CACHE_DIR="$PWD/build/pocl-cache"
ctest --test-dir build --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
