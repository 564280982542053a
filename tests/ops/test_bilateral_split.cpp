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
};

// Channel counts on and off the block, odd sizes, a single pixel.
const SplitCase kCases[] = {
    {"c32", 32, 5, 7},
    {"c5_odd", 5, 3, 11},
    {"c17", 17, 4, 9},
    {"one_pixel", 3, 1, 1},
};

void PrintTo(const SplitCase& c, std::ostream* os) {
  *os << c.name;
}

class BilateralSplitTest : public ::testing::TestWithParam<std::tuple<KernelConfig, SplitCase>> {};

TEST_P(BilateralSplitTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape shape{c.channels, c.h, c.w};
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
  split.enqueue(dcv, da, detail, smooth);

  const auto expected = ref::bilateralSplit(cv, shape, attention);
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
  rt.finish();
}

}  // namespace
}  // namespace banet::test
