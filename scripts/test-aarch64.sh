#!/usr/bin/env bash
# Cross-builds libbanet, banet_devices and banet_tests for aarch64-linux-gnu with Debian's
# g++-aarch64-linux-gnu and runs banet_devices and the operator and golden tests under
# qemu-user on arm64 PoCL (into build-aarch64/).
#
# Nothing of arm64 is installed on the host (apt would replace the host's libc and remove
# clang and the amd64 PoCL): the arm64 packages are fetched with `apt-get download` and
# unpacked with `dpkg-deb -x` into build-aarch64/sysroot, which is both the compiler's
# sysroot (cmake/toolchains/aarch64-linux-gnu.cmake) and qemu's `-L` prefix. Two things
# qemu-user does not redirect into that prefix are handled here:
#  - PoCL looks for its kernel library next to libpocl.so with faccessat(), which qemu
#    passes to the host as it is: the ICD file names libpocl by its path in the sysroot,
#    so PoCL's own directory is the sysroot's;
#  - PoCL links each kernel by running the `ld` it finds on PATH, and the child runs
#    natively: build-aarch64/host-bin/aarch64-unknown-linux-gnu-ld, found first on PATH,
#    runs the host's cross linker on the sysroot's libraries.
#
# Usage: scripts/test-aarch64.sh [--ops] [--all] [--jobs N]
#   --ops     every operator against its reference in one configuration (~15 min more)
#   --all     every test of banet_tests (about an hour on 2 cores) instead of the set below
#   --jobs N  test processes side by side (gtest shards; default: the number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."

# What CI runs: the whole network against PyTorch (disparity and every intermediate) on
# the smallest fixture pair in the device's own configuration, which runs every BANet-2D
# operator's kernels and checks each one's output; the operators the network does not use
# (BANet-3D's) against their naive CPU references in one configuration (fp32, CPU tiles);
# and every operator's bad-input test. Under emulation a kernel build takes seconds (the
# network's about three minutes), so every operator against its reference is left to
# --ops, and the other configurations, which test.sh runs on the host, to --all.
operators='*Errors.*:ImagePadding.*:ImageInputStaging.*:CropOutputPlane.*'
operators+=':Ops/Conv3d*f32_cb8_cpu:Ops/ConvTranspose3d*f32_cb8_cpu:Ops/L2Normalize*f32_cb8_cpu'
ops_set='Ops/*f32_cb8_cpu'
golden='Fixtures/Banet2dGolden.DisparityMatchesPyTorch/pair_64x96'
golden+=':Fixtures/Banet2dGolden.IntermediatesMatchPyTorch/pair_64x96'

all=0
jobs=$(nproc 2>/dev/null || echo 2)
while [ $# -gt 0 ]; do
  case $1 in
    --all) all=1 ;;
    --ops) operators+=":$ops_set" ;;
    --jobs) jobs=$2; shift ;;
    -h | --help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test-aarch64: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

root=$PWD/build-aarch64
sysroot=$root/sysroot
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive

echo "== aarch64: host tools"
host_packages=()
command -v aarch64-linux-gnu-g++ >/dev/null || host_packages+=(g++-aarch64-linux-gnu)
command -v qemu-aarch64-static >/dev/null || host_packages+=(qemu-user-static)
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $sudo dpkg --add-architecture arm64
  $sudo apt-get update -q
fi
if [ ${#host_packages[@]} -gt 0 ]; then
  $sudo apt-get install -y -q --no-install-recommends "${host_packages[@]}"
fi
if [ -z "$(apt-cache policy libpocl2:arm64 | sed -n 's/ *Candidate: //p' | grep -v none)" ]; then
  $sudo apt-get update -q  # arm64 added earlier, but its package lists never fetched
fi

echo "== aarch64: sysroot of Debian's arm64 packages"
# The closure of what the build and the run need; arch-all packages (headers, PoCL's
# common files) come as they are.
roots=(pocl-opencl-icd:arm64 ocl-icd-libopencl1:arm64 ocl-icd-opencl-dev:arm64
       libgtest-dev:arm64 libstdc++-12-dev:arm64 libc6-dev:arm64
       nlohmann-json3-dev libeigen3-dev opencl-c-headers)
packages=()
for p in $(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts \
             --no-breaks --no-replaces --no-enhances "${roots[@]}" | grep -v '^ ' |
           grep -v '^<' | sort -u); do
  case $p in
    *:arm64) packages+=("$p") ;;
    *) arch=$(apt-cache show --no-all-versions "$p" | sed -n 's/^Architecture: //p' | head -n 1)
       [ "$arch" = all ] && packages+=("$p") ;;
  esac
done
# The .deb file names carry the versions: the sysroot is remade when one changes.
manifest=$(apt-get download --print-uris "${packages[@]}" | awk '{print $2}' | sort)
if [ -f "$sysroot/.packages" ] && [ "$(cat "$sysroot/.packages")" = "$manifest" ]; then
  echo "sysroot up to date (${#packages[@]} packages)"
else
  rm -rf "$root/debs" "$sysroot"
  mkdir -p "$root/debs" "$sysroot"
  (cd "$root/debs" && apt-get download -q -o APT::Sandbox::User=root "${packages[@]}")
  for deb in "$root"/debs/*.deb; do dpkg-deb -x "$deb" "$sysroot"; done
  echo "$manifest" >"$sysroot/.packages"
  rm -rf "$root/debs"
  echo "sysroot: ${#packages[@]} packages, $(du -sh "$sysroot" | cut -f1)"
fi

# The two redirections described at the top.
mkdir -p "$root/icd" "$root/host-bin"
libpocl=$(cd "$sysroot" && ls usr/lib/aarch64-linux-gnu/libpocl.so.2.* | head -n 1)
echo "$sysroot/$libpocl" >"$root/icd/pocl.icd"
cat >"$root/host-bin/aarch64-unknown-linux-gnu-ld" <<EOF
#!/usr/bin/env bash
# Written by scripts/test-aarch64.sh: arm64 PoCL's kernel link, run on the host.
args=()
for a in "\$@"; do
  case \$a in -L/*) args+=("-L$sysroot\${a#-L}") ;; *) args+=("\$a") ;; esac
done
exec aarch64-linux-gnu-ld --sysroot="$sysroot" "\${args[@]}"
EOF
chmod +x "$root/host-bin/aarch64-unknown-linux-gnu-ld"

echo "== aarch64: cross build"
cmake -S . -B "$root" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$PWD/cmake/toolchains/aarch64-linux-gnu.cmake" \
  -DBANET_AARCH64_SYSROOT="$sysroot" -DBANET_BUILD_TOOLS=OFF -DBANET_BUILD_BENCH=OFF
cmake --build "$root" -j"$(nproc 2>/dev/null || echo 2)" --target banet banet_devices banet_tests
file -b "$root/bin/banet_tests" | grep -q 'ARM aarch64' ||
  { echo "test-aarch64: banet_tests is not an aarch64 program" >&2; exit 1; }

echo "== aarch64: tests under qemu-user on arm64 PoCL"
export PATH="$root/host-bin:$PATH"
export OCL_ICD_VENDORS="$root/icd"
export POCL_CACHE_DIR="$root/pocl-cache"
run() { qemu-aarch64-static -L "$sysroot" "$@"; }
run "$root/bin/banet_devices" | grep -E '^\[|selected|OpenCL library'
# Worker 0 runs the golden tests (one build of the network's kernels, shared through
# PoCL's cache) and one share of the operator tests; each other worker two shares.
if [ $all -eq 1 ]; then
  golden='-'
  operators='*'
fi
shares=$((2 * jobs - 1))
count=$(run "$root/bin/banet_tests" --gtest_list_tests --gtest_filter="$operators:$golden" |
        grep -c '^  ')
echo "banet_tests: $count tests, $jobs processes side by side"
worker() {
  local w=$1 share
  if [ "$w" -eq 0 ] && [ "$golden" != - ]; then
    run "$root/bin/banet_tests" --gtest_filter="$golden" --gtest_brief=1 || return 1
  fi
  for ((share = (w == 0 ? 0 : 2 * w - 1); share <= (w == 0 ? 0 : 2 * w); ++share)); do
    GTEST_TOTAL_SHARDS=$shares GTEST_SHARD_INDEX=$share \
      run "$root/bin/banet_tests" --gtest_filter="$operators" --gtest_brief=1 || return 1
  done
}
rm -f "$root"/tests-*.log
start=$SECONDS
pids=()
for ((w = 0; w < jobs; ++w)); do
  worker $w >"$root/tests-worker-$w.log" 2>&1 &
  pids+=($!)
done
failed=0
for ((w = 0; w < jobs; ++w)); do
  if ! wait "${pids[$w]}"; then
    failed=1
    echo "-- worker $w failed:"
    cat "$root/tests-worker-$w.log"
  fi
done
passed=$(awk '/^\[  PASSED  \]/ {n += $4} END {print n + 0}' "$root"/tests-worker-*.log)
echo "banet_tests on aarch64: $passed of $count passed in $((SECONDS - start)) s"
[ "$passed" -eq "$count" ] || failed=1
exit $failed
