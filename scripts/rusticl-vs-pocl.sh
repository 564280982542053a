#!/usr/bin/env bash
# The same disparity on two OpenCL drivers, timed in one run: Middlebury Aloe at half size
# (Debian's opencv-doc) through banet_stereo on PoCL and on rusticl (Mesa's llvmpipe,
# RUSTICL_ENABLE=llvmpipe), each in its auto configuration unless told otherwise. Each
# driver first runs one warm-up pair (kernel builds, shader caches), then RUNS timed pairs
# in the same process; the per-pair times banet_stereo prints give each driver's median.
# Prints both medians, rusticl / PoCL, and the largest disparity difference
# (tools/pfm_diff.py; fails above 1e-3 px). Files go to out/rusticl-vs-pocl/.
# Needs a build (scripts/build.sh) and the ICDs pocl-opencl-icd and mesa-opencl-icd.
set -euo pipefail
cd "$(dirname "$0")/.."

usage() {
  cat <<'USAGE'
Usage: scripts/rusticl-vs-pocl.sh [--runs N] [--pocl-config SPEC] [--rusticl-config SPEC]
  --runs N                timed pairs per driver after the warm-up (default 3)
  --pocl-config SPEC      banet_stereo --config for PoCL (default: auto)
  --rusticl-config SPEC   banet_stereo --config for rusticl (default: auto), e.g.
                          cb=4,storage=buffer,tiles=gpu
USAGE
}

runs=3
pocl_config=""
rusticl_config=""
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --pocl-config) pocl_config=$2; shift 2 ;;
    --rusticl-config) rusticl_config=$2; shift 2 ;;
    --help|-h) usage; exit 0 ;;
    *) echo "rusticl-vs-pocl: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
case "$runs" in ''|*[!0-9]*|0) echo "rusticl-vs-pocl: --runs needs a positive integer" >&2; exit 2 ;; esac

export RUSTICL_ENABLE=llvmpipe
export POCL_CACHE_DIR="$PWD/build/pocl-cache"
export MESA_SHADER_CACHE_DIR="$PWD/build/mesa-shader-cache"
[ -x build/bin/banet_stereo ] || { echo "rusticl-vs-pocl: build first (scripts/build.sh)" >&2; exit 3; }

out=out/rusticl-vs-pocl
mkdir -p "$out"
data=/usr/share/doc/opencv-doc/examples/data
for side in L R; do
  image="$data/aloe$side.jpg"
  if [ ! -f "$image" ] && [ -f "$image.gz" ]; then gunzip -c "$image.gz" > "$out/aloe$side.jpg"; fi
  [ -f "$image" ] && cp "$image" "$out/aloe$side.jpg"
  [ -f "$out/aloe$side.jpg" ] || { echo "rusticl-vs-pocl: $image not found (apt-get install opencv-doc)" >&2; exit 3; }
done

# Device ids by platform name: indices depend on the ICDs installed.
device_of() {
  build/bin/banet_devices | awk -v want="$1" '
    /^\[[0-9]+:[0-9]+\]/ { id = substr($1, 2, length($1) - 2) }
    /^  platform:/ && index($0, want) && !found { print id; found = 1 }'
}

# run NAME DEVICE CONFIG: warm-up pair plus $runs timed pairs; prints the median ms.
run() {
  local name=$1 device=$2 config=$3 list="$out/$1.list" i
  echo "aloeL.jpg aloeR.jpg $name-warmup.pfm" > "$list"
  for i in $(seq "$runs"); do echo "aloeL.jpg aloeR.jpg $name-$i.pfm" >> "$list"; done
  local args=(--list "$list" --scale 0.5 --device "$device")
  [ -n "$config" ] && args+=(--config "$config")
  build/bin/banet_stereo "${args[@]}" > "$out/$name.log" 2>&1 ||
    { echo "rusticl-vs-pocl: banet_stereo on $name failed:" >&2; cat "$out/$name.log" >&2; exit 1; }
  grep -m1 'config:' "$out/$name.log" | sed "s/^banet_stereo: /$name /" >&2
  # "[i/n] L -> OUT: WxH, disparity A .. B px, T ms" for the timed pairs (i >= 2)
  sed -n 's/^\[\([0-9]*\)\/[0-9]*\] .* \([0-9.]*\) ms$/\1 \2/p' "$out/$name.log" |
    awk '$1 >= 2 { print $2 }' | sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'
}

pocl=$(device_of "Portable Computing Language")
rusticl=$(device_of "rusticl")
[ -n "$pocl" ] || { echo "rusticl-vs-pocl: no PoCL device (apt-get install pocl-opencl-icd)" >&2; exit 3; }
[ -n "$rusticl" ] || { echo "rusticl-vs-pocl: no rusticl device (apt-get install mesa-opencl-icd)" >&2; exit 3; }
echo "rusticl-vs-pocl: Aloe half size, 1 warm-up + $runs timed pairs per driver; PoCL [$pocl], rusticl [$rusticl]" >&2
pocl_ms=$(run pocl "$pocl" "$pocl_config")
rusticl_ms=$(run rusticl "$rusticl" "$rusticl_config")
echo "PoCL    median $pocl_ms ms per pair"
echo "rusticl median $rusticl_ms ms per pair"
awk -v r="$rusticl_ms" -v p="$pocl_ms" 'BEGIN { printf "rusticl / PoCL = %.1f\n", r / p }'
echo -n "disparity, rusticl against PoCL: "
python3 tools/pfm_diff.py "$out/pocl-1.pfm" "$out/rusticl-1.pfm" --max-abs 1e-3
