// Tests of the work-group choice (host/runtime/launch_size.cpp) without a device: the limits
// a kernel reports are all it reads, so kernels here are limits with a null handle.
#include "host/runtime/launch_size.h"

#include <gtest/gtest.h>

#include "host/runtime/runtime.h"

namespace banet::runtime {
namespace {

Kernel kernelWith(TileClass tiles, KernelLimits limits) {
  KernelConfig config;
  config.tiles = tiles;
  return Kernel(nullptr, "k", "", config, limits);
}

DeviceInfo gpu() {
  DeviceInfo d;
  d.type = CL_DEVICE_TYPE_GPU;
  return d;
}

TEST(LaunchSize, CpuTilesKeepTheOpsGroupWithinTheKernelsLimit) {
  KernelLimits limits;
  limits.max_work_group = 8;
  const Range local = chooseLocalSize(DeviceInfo{}, kernelWith(TileClass::kCpu, limits),
                                      Range(100, 7), Range(16, 1));
  EXPECT_EQ(local.size[0], 8u);  // 16 halved to the limit
  EXPECT_EQ(local.size[1], 1u);
}

TEST(LaunchSize, GpuTilesFitTheLaunch) {
  KernelLimits limits;
  limits.max_work_group = 256;
  limits.preferred_multiple = 32;
  const Range local =
      chooseLocalSize(gpu(), kernelWith(TileClass::kGpu, limits), Range(3, 200), Range(16, 1));
  EXPECT_EQ(local.size[0], 4u);  // 3 rounded up to a power of two, not a whole group
  EXPECT_GT(local.size[1], 1u);
}

// A kernel that declares reqd_work_group_size (a local tile sized at build time) runs with
// exactly that size, whatever the tile class or the op's CPU group.
TEST(LaunchSize, DeclaredGroupSizeIsKept) {
  KernelLimits limits;
  limits.max_work_group = 256;
  limits.preferred_multiple = 32;
  limits.required_local[0] = 16;
  limits.required_local[1] = 1;
  limits.required_local[2] = 1;
  for (TileClass tiles : {TileClass::kCpu, TileClass::kGpu}) {
    const Range local =
        chooseLocalSize(gpu(), kernelWith(tiles, limits), Range(3, 200, 5), Range(4, 4, 1));
    EXPECT_EQ(local.size[0], 16u);
    EXPECT_EQ(local.size[1], 1u);
    EXPECT_EQ(local.size[2], 1u);
  }
}

}  // namespace
}  // namespace banet::runtime
