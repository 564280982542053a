#!/usr/bin/env bash
# Configures, builds (Release, build/) and runs the whole test suite on the default
# OpenCL device (PoCL's CPU device on a machine without a GPU).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -R Conv2d]
set -euo pipefail
cd "$(dirname "$0")/.."

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
# PoCL caches compiled kernels here instead of ~/.cache/pocl (also set per test by CMake).
export POCL_CACHE_DIR="$PWD/build/pocl-cache"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
