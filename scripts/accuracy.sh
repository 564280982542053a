#!/usr/bin/env bash
# The numbers of docs/accuracy.md: banet_eval (the shipped model and OpenCV StereoSGBM with
# --sgbm auto: per pair the lowest-EPE of six standard configurations, each one reported) on
#   1. the held-out synthetic split (tools/synth_stereo.py --recipe v1 test seeds, the split
#      docs/accuracy.md has tracked from the first model; generated into data/synth/test/
#      first if missing, which needs the tools' venv: tools/setup-venv.sh),
#   2. the held-out split of recipe v2, the data the model is now trained on
#      (data/synth-v2/test/, generated likewise),
#   3. Middlebury Aloe at half size (Debian's opencv-doc: aloeL.jpg, aloeR.jpg, aloeGT.png,
#      GT in full-size pixels, 0 = unknown; banet_eval halves images and GT values), with the
#      attention map's histogram (--attention).
# Writes out/accuracy/{synth_test,synth_v2_test,aloe_half}.json, banet_eval's tables (*.txt),
# the Markdown tables of docs/accuracy.md (tables.md, tools/accuracy_tables.py), error maps,
# and the CPU they ran on (cpu.txt).
# Usage: scripts/accuracy.sh [extra banet_eval options, e.g. --device gpu]
#   BANET_EVAL=other/bin/banet_eval scripts/accuracy.sh   uses another build of the tool
set -euo pipefail
cd "$(dirname "$0")/.."
eval_tool=${BANET_EVAL:-build/bin/banet_eval}
[ -n "${BANET_EVAL:-}" ] || [ -x "$eval_tool" ] || scripts/build.sh
export POCL_CACHE_DIR="$PWD/build/pocl-cache"
out=out/accuracy
mkdir -p "$out"
grep -m1 'model name' /proc/cpuinfo | tee "$out/cpu.txt" || true

# held_out_split RECIPE FOLDER NAME: generate the split if missing, then score it.
held_out_split() {
  local pairs=$2/test/pairs.txt
  if [ ! -f "$pairs" ]; then
    [ -x .venv/bin/python ] || { echo "accuracy: $pairs missing and no .venv (tools/setup-venv.sh)" >&2; exit 3; }
    .venv/bin/python tools/synth_stereo.py --out "$2" --recipe "$1" --train 0 --test 100
  fi
  echo "accuracy: held-out synthetic split, recipe $1 ($pairs)"
  "$eval_tool" --list "$pairs" --sgbm auto --json "$out/$3.json" "${extra[@]}" | tee "$out/$3.txt"
}
extra=("$@")
held_out_split v1 data/synth synth_test
held_out_split v2 data/synth-v2 synth_v2_test

data=/usr/share/doc/opencv-doc/examples/data
for f in aloeL.jpg aloeR.jpg aloeGT.png; do
  [ -f "$data/$f" ] || { echo "accuracy: $data/$f not found (apt-get install opencv-doc)" >&2; exit 3; }
done
echo "accuracy: Middlebury Aloe at half size"
"$eval_tool" --left "$data/aloeL.jpg" --right "$data/aloeR.jpg" --gt "$data/aloeGT.png" \
  --scale 0.5 --sgbm auto --attention --json "$out/aloe_half.json" --error-map "$out/maps" \
  "$@" | tee "$out/aloe_half.txt"

python3 tools/accuracy_tables.py \
  "Held-out synthetic split, recipe v1" "$out/synth_test.json" \
  "Held-out synthetic split, recipe v2" "$out/synth_v2_test.json" \
  "Middlebury Aloe, half size" "$out/aloe_half.json" > "$out/tables.md"
echo "accuracy: $out/tables.md"
