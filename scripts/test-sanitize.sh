#!/usr/bin/env bash
# Builds the library and tests with -fsanitize=address,undefined into build-sanitize/
# and runs the suite there on the default device: any memory error, undefined behaviour
# or leak of our own fails the run (PoCL's and Mesa's own process-lifetime allocations are
# suppressed, see tests/sanitizer/sanitizer_defaults.cpp). The rusticl and oclgrind labels
# are not registered in this build (tests/rusticl/, tests/oclgrind/).
# This build is also the one that loads OpenCL at run time (BANET_OPENCL_DLOPEN, with a
# shared libbanet): CI runs the whole suite once linked against libOpenCL (scripts/test.sh)
# and once with libOpenCL opened by the library, under the sanitizers, without a third build
# (the tests of label loader check that libbanet then has no libOpenCL dependency).
# The libFuzzer targets (tests/fuzz, BANET_FUZZ) are built in this tree too, so that CI
# runs them (scripts/fuzz.sh --build-dir build-sanitize) without a build of their own:
# libbanet then carries libFuzzer's coverage counters, which cost the tests here little.
# Usage: scripts/test-sanitize.sh [extra ctest arguments, e.g. -R FaultSweep]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# Compiled kernels do not depend on how the host code was built, so this run shares
# build/'s PoCL cache when there is one (a cold cache costs minutes under ASan).
cache="$PWD/build-sanitize/pocl-cache"
[ -d build/pocl-cache ] && cache="$PWD/build/pocl-cache"
# -O1 -g1 (line tables: enough for the sanitizers' symbolised stack traces), not
# RelWithDebInfo's -O2 -g: with g++, tests/ops/test_conv2d.cpp compiled in 38 s instead of
# 111 s under -fsanitize=address,undefined (2-core Xeon, beside another build).
# clang, not the default g++: it compiles this instrumented build in about half g++'s time
# (test_conv2d.cpp 14 s against 25 s, host/model/banet2d.cpp 12 s against 24 s, 2-core Xeon,
# beside a test run), and CI then builds the project with a second compiler (scripts/test.sh
# builds with the default one). In CI there (2026-12-20) the build took about 6 minutes and
# the run below 401 s (434 tests).
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBANET_SANITIZE=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DBANET_OPENCL_DLOPEN=ON -DBUILD_SHARED_LIBS=ON -DBANET_BUILD_BENCH=OFF -DBANET_POCL_CACHE_DIR="$cache" \
  -DBANET_FUZZ=ON
cmake --build build-sanitize -j"$jobs"
export POCL_CACHE_DIR="$cache"
export MESA_SHADER_CACHE_DIR="$PWD/build-sanitize/mesa-shader-cache"  # never in ~/.cache
# The sanitizers check host code. The parameterised operator and golden tests (Ops/*,
# Configs/*) run here in three of their ten kernel configurations, which between them take
# every host path of the others: f32_cb4_img_gpu (float images, cb 4 packing, GPU launch
# sizes), f16s_cb4_img_gpu (half images), f16e_cb8_cpu (half buffers, the fp16 precisions,
# CPU tiles). Float buffers are the default configuration, which every API, model and
# tool test here runs (cb 16). Left out: mad (a kernel macro against fma), f32_cb8_cpu,
# f32_cb4_cpu, f32_cb4_gpu, f32_cb16_cpu, f16s_cb8_cpu and f16e_cb4_img_gpu.
# scripts/test.sh runs the others (tests/CMakeLists.txt says where).
redundant='^(Ops|Configs)/.*(_mad_cpu|f32_cb8_cpu|f32_cb4_cpu|f32_cb4_gpu|f32_cb16_cpu|f16s_cb8_cpu|f16e_cb4_img_gpu)'
ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -E "$redundant" "$@"
