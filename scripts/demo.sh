#!/usr/bin/env bash
# The README's first command: installs what is missing (scripts/setup-debian.sh), builds
# (scripts/build.sh) and runs banet_stereo on the Middlebury "Aloe" pair that Debian's
# opencv-doc ships, at half size, writing pictures into out/:
#   out/aloe_disparity_color.png  colour disparity with a legend in pixels
#   out/aloe_attention.png        the attention map A (white: the detail branch leads)
#   out/aloe_confidence.png       confidence (white: the estimate is certain)
#   out/aloe_disparity.pfm        the disparity itself, float pixels (half-size image)
# Until trained weights ship (issue 5) this runs the untrained fixture weights: the
# pictures show that the pipeline works end to end, not what the scene's depth is.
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
echo "demo: these come from the UNTRAINED fixture weights until trained weights ship" \
  "(issue 5): the pipeline is real, the disparity is not meaningful yet"
