// Tests of ops::BilateralSplit (cl_kernels/bilateral_split.cl) against
// tests/reference/ref_bilateral_split.cpp.
#include "host/ops/bilateral_split.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_bilateral_split.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

struct SplitCase {
  const char* name;
  int channels, h, w;
  int depth;  // 1: a plane (BANet-2D's cost volume); more: a volume's slices (BANet-3D)
};

// Channel counts on and off the block, odd sizes, a single pixel.
const SplitCase kCases[] = {
    {"c32", 32, 5, 7, 1},          {"c5_odd", 5, 3, 11, 1},   {"c17", 17, 4, 9, 1},
    {"one_pixel", 3, 1, 1, 1},     {"volume_c8", 8, 3, 5, 4},  // the map scales every slice alike
    {"volume_c5_odd", 5, 2, 3, 3}, {"volume_c1", 1, 3, 5, 6},  // one channel: its 6 slices as
                                                               // channels (host/tensor/volume.h)
};

void PrintTo(const SplitCase& c, std::ostream* os) {
  *os << c.name;
}

class BilateralSplitTest : public ::testing::TestWithParam<std::tuple<KernelConfig, SplitCase>> {};

TEST_P(BilateralSplitTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const VolumeShape volume{c.channels, c.depth, c.h, c.w};
  const Shape shape = volume.planes();
  const Shape map{1, c.h, c.w};
  const auto cv = roundToStorage(randomValues(shape.elements(), 1), config.precision);
  // A is a sigmoid output in [0, 1].
  const auto attention =
      roundToStorage(randomValues(map.elements(), 2, 0.0f, 1.0f), config.precision);
  ops::BilateralSplit split(rt, {c.channels}, config);

  // Pre-filled outputs, so a pixel or block the kernel skips would show.
  DeviceTensor dcv = makeTensor(rt, shape, config, cv);
  DeviceTensor da = makeTensor(rt, map, config, attention);
  DeviceTensor detail = makeTensor(
      rt, shape, config, roundToStorage(randomValues(shape.elements(), 3), config.precision));
  DeviceTensor smooth = makeTensor(
      rt, shape, config, roundToStorage(randomValues(shape.elements(), 4), config.precision));
  if (c.depth == 1)
    split.enqueue(dcv, da, detail, smooth);
  else
    split.enqueue(dcv, volume, da, detail, smooth);

  // A volume's reference: the plane's, with the map repeated in every slice.
  std::vector<float> map_per_row;
  for (int d = 0; d < c.depth; ++d)
    map_per_row.insert(map_per_row.end(), attention.begin(), attention.end());
  const auto expected = ref::bilateralSplit(cv, shape, map_per_row);
  // One product (and 1 − A) in fp32: at most ~2 ulps of values below 1, so 1e-6 absolute;
  // mixing up A and 1 − A or a pixel's A errs by ~0.1.
  const Tolerance tol = storageTolerance(config, {1e-6, 1e-6});
  EXPECT_TRUE(allClose(download(rt, detail), expected.detail, shape, tol));
  EXPECT_TRUE(allClose(download(rt, smooth), expected.smooth, shape, tol));
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, detail), detail));
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, smooth), smooth));
}

std::string caseName(const ::testing::TestParamInfo<BilateralSplitTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, BilateralSplitTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(BilateralSplitErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  EXPECT_THROW(ops::BilateralSplit(rt, {0}, config), InvalidArgument);

  ops::BilateralSplit split(rt, {6}, config);
  DeviceTensor cv(rt, {6, 4, 5}, config);
  DeviceTensor a(rt, {1, 4, 5}, config);
  DeviceTensor detail(rt, {6, 4, 5}, config);
  DeviceTensor smooth(rt, {6, 4, 5}, config);
  DeviceTensor unallocated;
  DeviceTensor wrong_c(rt, {7, 4, 5}, config);
  DeviceTensor a_two_channels(rt, {2, 4, 5}, config);
  DeviceTensor a_small(rt, {1, 4, 4}, config);
  DeviceTensor out_short(rt, {6, 3, 5}, config);
  DeviceTensor out_wide(rt, {8, 4, 5}, config);
  EXPECT_THROW(split.enqueue(unallocated, a, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, unallocated, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a, unallocated, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a, detail, unallocated), InvalidArgument);
  EXPECT_THROW(split.enqueue(wrong_c, a, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a_two_channels, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a_small, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a, out_short, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a, detail, out_wide), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, a, cv, smooth), InvalidArgument);      // in place
  EXPECT_THROW(split.enqueue(cv, a, detail, detail), InvalidArgument);  // one output twice
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {6, 4, 5}, other);
  EXPECT_THROW(split.enqueue(cv, a, detail, other_layout), InvalidArgument);
  split.enqueue(cv, a, detail, smooth);  // and the valid call still works
  // Volumes: the shape must be the tensor's, the map one slice.
  const VolumeShape v{6, 2, 2, 5};
  EXPECT_THROW(split.enqueue(cv, {6, 2, 4, 5}, a, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, {7, 2, 2, 5}, a, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, {6, 0, 2, 5}, a, detail, smooth), InvalidArgument);
  EXPECT_THROW(split.enqueue(cv, v, a, detail, smooth), InvalidArgument);  // map of 4 rows
  DeviceTensor a_slice(rt, {1, 2, 5}, config);
  split.enqueue(cv, v, a_slice, detail, smooth);
  rt.finish();
}

}  // namespace
}  // namespace banet::test
