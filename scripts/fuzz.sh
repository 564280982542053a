#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang into build-fuzz/ (or the tree
# --build-dir names) and runs each for a fixed time from its seed corpus
# (tests/fuzz/corpus/<target>/), as many side by side as there are cores. Inputs that found
# new coverage go to <tree>/fuzz/<target>/corpus/, findings to .../crashes/, the full log
# to .../log.txt. Prints the executions per target; exits 1 on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'EOF'
Usage: scripts/fuzz.sh [--seconds N] [--build-dir DIR] [TARGET...]
  --seconds N  run each target N seconds (default 60)
  --build-dir DIR
               build and run the targets of DIR, a tree configured with -DBANET_FUZZ=ON
               (CI: build-sanitize, scripts/test-sanitize.sh) instead of making build-fuzz
  TARGET       safetensors, binary_cache, pfm, image (default: every target built)
Needs clang with libFuzzer (Debian: clang libclang-rt-14-dev; scripts/setup-debian.sh).
Reproduce a finding: build-fuzz/bin/fuzz_<target> build-fuzz/fuzz/<target>/crashes/<file>
(with --build-dir: DIR/bin/..., DIR/fuzz/...)
EOF
}

seconds=60
build=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds)
      if [ $# -lt 2 ] || ! [[ "$2" =~ ^[1-9][0-9]*$ ]]; then usage >&2; exit 2; fi
      seconds=$2
      shift 2
      ;;
    --build-dir)
      if [ $# -lt 2 ] || ! [ -f "$2/CMakeCache.txt" ] ||
         ! grep -q '^BANET_FUZZ:BOOL=ON' "$2/CMakeCache.txt"; then
        echo "fuzz: --build-dir needs a build tree configured with -DBANET_FUZZ=ON" >&2
        exit 2
      fi
      build=$2
      shift 2
      ;;
    -h | --help) usage; exit 0 ;;
    -*) usage >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

# Largest input per target, room for a small valid file of each kind: a few tensors, a
# 32x32 float plane, a small picture, a cache file of a few KB.
declare -A max_len=([safetensors]=8192 [binary_cache]=4096 [pfm]=4200 [image]=16384)
# OpenCV allocates the picture a header claims, up to its cap of 2^30 pixels
# (CV_IO_MAX_IMAGE_PIXELS), before it finds the data missing: 3 GiB of BGR8 from a file of
# a few bytes. That is OpenCV's limit, not a finding of ours; one allocation past it is.
declare -A extra=([image]="-malloc_limit_mb=3300")

jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
if [ -z "$build" ]; then
  build=build-fuzz
  # The fuzz build keeps assertions on (no NDEBUG): a failed assert is a finding too.
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DBANET_FUZZ=ON -DBANET_BUILD_TESTS=OFF \
    -DBANET_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" >/dev/null
fi
cmake --build "$build" -j"$jobs" --target banet_fuzz_targets

if [ ${#targets[@]} -eq 0 ]; then
  for t in safetensors binary_cache pfm image; do
    if [ -x "$build/bin/fuzz_$t" ]; then targets+=("$t"); fi
  done
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=0:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
summary=()
declare -A pids=()
# The targets run in the background (for their pids), where a script's children ignore ^C.
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; exit 130' INT TERM

launch() {
  local t=$1 bin="$build/bin/fuzz_$1" work="$build/fuzz/$1" dict=()
  if [ ! -x "$bin" ] || [ -z "${max_len[$t]:-}" ]; then echo "fuzz: no target '$t'" >&2; exit 2; fi
  mkdir -p "$work/corpus" "$work/crashes"
  [ -f "tests/fuzz/$t.dict" ] && dict=("-dict=tests/fuzz/$t.dict")
  echo "== fuzz_$t: ${seconds} s"
  # shellcheck disable=SC2086  # extra holds separate words
  "$bin" "$work/corpus" "tests/fuzz/corpus/$t" "${dict[@]}" ${extra[$t]:-} \
    -max_total_time="$seconds" -max_len="${max_len[$t]}" -timeout=25 -print_final_stats=1 \
    -artifact_prefix="$work/crashes/" >"$work/log.txt" 2>&1 &
  pids[$t]=$!
}

finish() {
  local t=$1 work="$build/fuzz/$1" rc=0 pid=${pids[$1]}
  wait "$pid" || rc=$?
  unset "pids[$t]"
  # A finding aborts the target before it removes its scratch files (tests/fuzz/
  # fuzz_input_file.h names them by pid).
  rm -rf /dev/shm/banet-fuzz-*-"$pid"* "${TMPDIR:-/tmp}"/banet-fuzz-*-"$pid"*
  local execs result="no finding"
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -n 1)
  if [ "$rc" -ne 0 ]; then
    local unit
    unit=$(sed -n 's/.*Test unit written to //p' "$work/log.txt" | tail -n 1)
    result="FINDING (exit $rc): ${unit:-no input saved}, see $work/log.txt"
    failed+=("$t")
    grep -m 5 -E '^fuzz_|^==[0-9]+==ERROR|runtime error|^SUMMARY|libFuzzer: ' "$work/log.txt" || true
  fi
  summary+=("$(printf '%-13s %12s executions  %s' "$t" "${execs:-?}" "$result")")
}

# One target per core at a time: each is one process on one core.
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  batch=("${targets[@]:i:jobs}")
  for t in "${batch[@]}"; do launch "$t"; done
  for t in "${batch[@]}"; do finish "$t"; done
done

echo "== fuzz summary (${seconds} s per target, $(($(date +%s) - start)) s in all with the build)"
printf '%s\n' "${summary[@]}"
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: findings in ${failed[*]}" >&2; exit 1; }
