#!/usr/bin/env bash
# The real-GPU check of issue 11: builds BANet-CL on a machine with a GPU and its vendor's
# OpenCL ICD (e.g. the lent NVIDIA H100 machine), lists the OpenCL devices, runs the
# operator and golden tests in the GPU-class configurations (fp32, fp16 storage, and fp16
# arithmetic where the device has cl_khr_fp16), and banet_bench at 512x512 and
# 960x544 on the GPU in its auto configuration and in the forced GPU-class one.
# Everything it measures goes to $OUT (default out/gpu-check/): logs, ctest XML, bench JSON.
# Usage: scripts/gpu-check.sh            (needs cmake, g++, OpenCL headers and loader,
#                                          Eigen, GoogleTest, nlohmann-json; no network)
set -uo pipefail
cd "$(dirname "$0")/.."
OUT="${OUT:-$PWD/out/gpu-check}"
mkdir -p "$OUT"
log() { echo "== $*" | tee -a "$OUT/summary.txt"; }

log "machine: $(uname -a)"
command -v nvidia-smi >/dev/null && nvidia-smi > "$OUT/nvidia-smi.txt" 2>&1
ls /etc/OpenCL/vendors/ > "$OUT/icds.txt" 2>&1
missing=""
for tool in cmake g++ make; do command -v "$tool" >/dev/null || missing+=" $tool"; done
for hdr in /usr/include/CL/cl.h /usr/include/eigen3/Eigen/Core /usr/include/gtest/gtest.h \
           /usr/include/nlohmann/json.hpp; do
  [ -e "$hdr" ] || missing+=" $hdr"
done
if [ -n "$missing" ]; then
  log "cannot build, missing:$missing (Debian: scripts/setup-debian.sh)"
  exit 3
fi

log "build"
cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release > "$OUT/build.log" 2>&1 &&
  cmake --build build-gpu -j"$(nproc)" >> "$OUT/build.log" 2>&1 || {
  log "build failed (tail of build.log):"; tail -30 "$OUT/build.log" | tee -a "$OUT/summary.txt"
  exit 4
}
export POCL_CACHE_DIR="$PWD/build-gpu/pocl-cache"
build-gpu/bin/banet_devices > "$OUT/devices.txt" 2>&1
cat "$OUT/devices.txt" >> "$OUT/summary.txt"
if ! grep -q "(GPU)" "$OUT/devices.txt"; then
  log "no OpenCL GPU device listed; stopping"
  exit 5
fi
export BANET_DEVICE=gpu

# Operator and golden tests. test::allConfigs() holds the GPU-class configurations (cb 4,
# GPU tiles, image storage in fp32, fp16 storage and emulated fp16; real fp16 arithmetic
# where the device has cl_khr_fp16), and every op and the golden network run in them.
log "operator and golden tests"
timeout 1200 build-gpu/bin/banet_tests --gtest_filter='Ops/*:Fixtures/*:Configs/*:Layouts/*' \
  --gtest_output="xml:$OUT/tests.xml" > "$OUT/tests.log" 2>&1
echo "rc=$? $(grep -E '^\[  (PASSED|FAILED)  \]' "$OUT/tests.log" | head -3 | tr '\n' ' ')" |
  tee -a "$OUT/summary.txt"
grep "\[golden\]" "$OUT/tests.log" >> "$OUT/summary.txt"

for config in "" "gpu"; do
  name=${config:-auto}
  log "banet_bench --config '$config' at 512x512 and 960x544"
  timeout 600 build-gpu/bin/banet_bench --device gpu ${config:+--config "$config"} \
    --size 512x512 --size 960x544 --runs 5 --json "$OUT/bench-$name.json" \
    > "$OUT/bench-$name.txt" 2>&1
  echo "rc=$?" | tee -a "$OUT/summary.txt"
  grep -iE "median|config|peak|timing" "$OUT/bench-$name.txt" | head -20 >> "$OUT/summary.txt"
done
log "done; results in $OUT"
