#!/usr/bin/env bash
# Builds (scripts/build.sh) and runs the whole test suite: on the default OpenCL device
# (PoCL's CPU device on a machine without a GPU; BANET_DEVICE picks another), and where
# they are installed, the labels rusticl (Mesa's rusticl) and oclgrind (kernel checks).
# Usage: scripts/test.sh [extra ctest arguments, e.g. -R Conv2d, or -LE 'rusticl|oclgrind'
#        for the default device alone]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
# PoCL and Mesa (rusticl) cache compiled kernels here instead of in ~/.cache (CMake also
# sets them for the tests that use them).
export POCL_CACHE_DIR="$PWD/build/pocl-cache"
export MESA_SHADER_CACHE_DIR="$PWD/build/mesa-shader-cache"
ctest --test-dir build --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
