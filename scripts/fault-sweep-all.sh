#!/usr/bin/env bash
# The exhaustive OpenCL fault sweep (tests/fault/test_fault_sweep.cpp, BANET_FAULT_SWEEP=all):
# every OpenCL call of a context's life failed once, under ASan/UBSan/LSan, in slices
# (BANET_FAULT_SLICE=K/8), each slice one process pinned to one core. Hours of work: a
# slice of the buffer scenario took about 25 minutes on one core of a 2-core AMD EPYC
# (docs/reliability.md, section "OpenCL failures", has the figures of each run).
#
# Its own build tree, build-sweep/: the sanitizers of scripts/test-sanitize.sh at -O2
# (a life took 2.6 s there against 3.2 s at that build's -O1; the sanitizers check the same)
# and without the fuzz targets' coverage counters. Slices run by different builds fail the
# same calls when the call count and sequence fingerprint printed at the top of their logs
# agree.
#
# Usage: scripts/fault-sweep-all.sh [--jobs J] [--filter GTEST_FILTER] [SLICE...]
#   SLICE: 0..7 (default: all eight); --jobs: slices at a time (default: the cores);
#   --filter: the scenarios (default FaultSweep.*). Logs: build-sweep/logs/<filter>-slice-K-of-8.log.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '/^# Usage:/,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; }
cores=$(nproc 2>/dev/null || echo 1)
jobs=$cores
filter='FaultSweep.*'
slices=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs=${2:?--jobs needs a number}; shift 2 ;;
    --filter) filter=${2:?--filter needs a gtest filter}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    [0-7]) slices+=("$1"); shift ;;
    *) echo "fault-sweep-all.sh: unknown argument '$1' (slices are 0..7)" >&2; usage >&2; exit 2 ;;
  esac
done
[ ${#slices[@]} -gt 0 ] || slices=(0 1 2 3 4 5 6 7)
case "$jobs" in ''|*[!0-9]*|0) echo "fault-sweep-all.sh: --jobs must be a positive number" >&2; exit 2 ;; esac

cache="$PWD/build-sweep/pocl-cache"
[ -d build/pocl-cache ] && cache="$PWD/build/pocl-cache"  # compiled kernels do not depend on the host build
cmake -S . -B build-sweep -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBANET_SANITIZE=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DBANET_OPENCL_DLOPEN=ON -DBUILD_SHARED_LIBS=ON -DBANET_BUILD_BENCH=OFF -DBANET_BUILD_TOOLS=OFF \
  -DBANET_POCL_CACHE_DIR="$cache" >/dev/null
cmake --build build-sweep -j"$jobs" --target banet_fault_tests
export POCL_CACHE_DIR="$cache" BANET_FAULT_SWEEP=all
export MESA_SHADER_CACHE_DIR="$PWD/build-sweep/mesa-shader-cache"
mkdir -p build-sweep/logs
tag=$(printf '%s' "$filter" | tr -c 'A-Za-z0-9' '_')  # the logs of one filter
echo "fault-sweep-all.sh: $(git rev-parse --short HEAD 2>/dev/null || echo '?')$(git diff --quiet HEAD 2>/dev/null || echo ' (uncommitted changes)'), slices ${slices[*]}, $jobs at a time, $filter"

pin() {  # one core per slice where taskset is there
  if command -v taskset >/dev/null; then taskset -c "$1" "${@:2}"; else "${@:2}"; fi
}
run_slice() {  # worker core, slice
  local log="build-sweep/logs/$tag-slice-$2-of-8.log"
  echo "  slice $2 started on core $1 ($(date -u +%H:%M:%S)), log $log"
  if BANET_FAULT_SLICE="$2/8" pin "$1" build-sweep/bin/banet_fault_tests --gtest_filter="$filter" >"$log" 2>&1; then
    echo "  slice $2 passed ($(date -u +%H:%M:%S))"
  else
    echo "  slice $2 FAILED ($(date -u +%H:%M:%S)): see $log"
    return 1
  fi
}

status=0
pids=()
for ((w = 0; w < jobs && w < ${#slices[@]}; ++w)); do
  ( rc=0; for ((i = w; i < ${#slices[@]}; i += jobs)); do
      run_slice $((w % cores)) "${slices[$i]}" || rc=1
    done; exit $rc ) &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
for s in "${slices[@]}"; do
  grep -hE "failable OpenCL calls|calls failed one at a time|absorbed \(|^\[  (PASSED|FAILED)" \
    "build-sweep/logs/$tag-slice-$s-of-8.log" | sed "s/^/slice $s: /"
done
exit $status
