#!/usr/bin/env bash
# The README's first command: installs what is missing (scripts/setup-debian.sh), builds
# (scripts/build.sh) and runs banet_stereo on the Middlebury "Aloe" pair that Debian's
# opencv-doc ships, at half size, writing pictures into out/:
#   out/aloe_disparity_color.png  colour disparity with a legend in pixels
#   out/aloe_attention.png        the attention map A (white: the detail branch leads)
#   out/aloe_confidence.png       confidence (white: the estimate is certain)
#   out/aloe_disparity.pfm        the disparity itself, float pixels (half-size image)
# It runs the shipped model, models/banet2d.safetensors: trained here on synthetic pairs
# only, on a CPU budget (docs/training.md); how it scores against OpenCV StereoSGBM on this
# very pair is in docs/accuracy.md (scripts/accuracy.sh).
# Usage: scripts/demo.sh [extra banet_stereo options, e.g. --device gpu]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
scripts/build.sh

data=/usr/share/doc/opencv-doc/examples/data
mkdir -p out
pair=()
for side in L R; do
  image="$data/aloe$side.jpg"
  if [ ! -f "$image" ] && [ -f "$image.gz" ]; then  # some releases compress the examples
    gunzip -c "$image.gz" > "out/aloe$side.jpg"
    image="out/aloe$side.jpg"
  fi
  [ -f "$image" ] || { echo "demo: $image not found (apt-get install opencv-doc)" >&2; exit 3; }
  pair+=("$image")
done

export POCL_CACHE_DIR="$PWD/build/pocl-cache"
echo "demo: Middlebury Aloe at half size (the first run also builds the OpenCL kernels)"
build/bin/banet_stereo --left "${pair[0]}" --right "${pair[1]}" --scale 0.5 \
  --output out/aloe_disparity.pfm --color out/aloe_disparity_color.png \
  --attention out/aloe_attention.png --confidence out/aloe_confidence.png --timings "$@"
echo "demo: wrote out/aloe_disparity_color.png, out/aloe_attention.png," \
  "out/aloe_confidence.png and out/aloe_disparity.pfm"
echo "demo: model models/banet2d.safetensors (synthetic-data training on a CPU budget;" \
  "its accuracy against OpenCV StereoSGBM: docs/accuracy.md)"
