// Tests of ops::DisparityRegression (cl_kernels/disparity_regression.cl) against
// tests/reference/ref_disparity_regression.cpp.
#include "host/ops/disparity_regression.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_disparity_regression.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

struct RegressionCase {
  const char* name;
  int disparities, h, w;
  float logit_scale;  // aggregation outputs are uniform in [-scale, scale]
  bool confidence;    // also request the confidence output
};

// D on and off the block, D = 1, odd sizes, and logits whose exp overflows fp32 (e^100)
// unless the softmax subtracts the maximum. BANet-3D's one-channel volumes of D slices are
// D×H×W tensors (host/tensor/volume.h): these same cases.
const RegressionCase kCases[] = {
    {"d48_confidence", 48, 5, 7, 4.0f, true},  {"d13_no_confidence", 13, 3, 9, 2.0f, false},
    {"d5_confidence", 5, 4, 3, 1.0f, true},    {"large_logits_pm100", 48, 3, 5, 100.0f, true},
    {"single_disparity", 1, 2, 3, 1.0f, true}, {"d20_row", 20, 1, 11, 8.0f, true},
};

void PrintTo(const RegressionCase& c, std::ostream* os) {
  *os << c.name;
}

class DisparityRegressionTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, RegressionCase>> {};

TEST_P(DisparityRegressionTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.disparities, c.h, c.w};
  const float s = c.logit_scale;
  const auto agg0 = roundToStorage(randomValues(in_shape.elements(), 1, -s, s), config.precision);
  const auto agg1 = roundToStorage(randomValues(in_shape.elements(), 2, -s, s), config.precision);
  ops::DisparityRegression regression(rt, {c.disparities}, config);
  const Shape map = regression.outputShape(in_shape);
  const auto attention =
      roundToStorage(randomValues(map.elements(), 3, 0.0f, 1.0f), config.precision);

  // Pre-filled outputs, so a pixel the kernel skips would show.
  DeviceTensor dagg0 = makeTensor(rt, in_shape, config, agg0);
  DeviceTensor dagg1 = makeTensor(rt, in_shape, config, agg1);
  DeviceTensor da = makeTensor(rt, map, config, attention);
  DeviceTensor disparity = makeTensor(
      rt, map, config, roundToStorage(randomValues(map.elements(), 4), config.precision));
  DeviceTensor confidence = makeTensor(
      rt, map, config, roundToStorage(randomValues(map.elements(), 5), config.precision));
  regression.enqueue(dagg0, dagg1, da, disparity, c.confidence ? &confidence : nullptr);

  const auto expected = ref::disparityRegression(agg0, agg1, attention, in_shape);
  // Each e = exp(C − max) carries a relative error of a few ulps of |C − max| ≤ 2·scale
  // (the fp32 fused cost and its subtraction), and the mean Σd·P moves by at most D times
  // that: 3e-7·D·(1 + scale) bounds it with margin (1.5e-3 for D = 48 at ±100), while a
  // dropped level, lane or wrong fusion moves the estimate by ~0.1 or more.
  const double abs = 1e-6 + 3e-7 * c.disparities * (1.0 + s);
  EXPECT_TRUE(allClose(download(rt, disparity), expected.disparity, map,
                       storageTolerance(config, {abs, 1e-5})));
  if (c.confidence) {
    // A probability mass in [0, 1]: the same relative errors without the factor D.
    const double conf_abs = 1e-6 + 3e-7 * (1.0 + s);
    EXPECT_TRUE(allClose(download(rt, confidence), expected.confidence, map,
                         storageTolerance(config, {conf_abs, 1e-5})));
  }
}

std::string caseName(const ::testing::TestParamInfo<DisparityRegressionTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, DisparityRegressionTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

// Costs of −80 with one level per pixel at +100: e^100 overflows fp32 (and anything past
// 11 overflows fp16), so only a max-subtracted fp32 softmax recovers the peak level.
TEST(DisparityRegressionStability, LargeLogitsGiveThePeakLevel) {
  auto& rt = testRuntime();
  for (const KernelConfig& config : allConfigs()) {
    const int disparities = 24, h = 2, w = 3;
    const Shape in_shape{disparities, h, w};
    std::vector<float> agg(in_shape.elements(), -80.0f);
    const auto peak = [&](int p) { return (7 * p) % disparities; };  // levels 0, 7, 14, 21, ...
    for (int p = 0; p < h * w; ++p) agg[static_cast<std::size_t>(peak(p)) * h * w + p] = 100.0f;
    ops::DisparityRegression regression(rt, {disparities}, config);
    const Shape map = regression.outputShape(in_shape);
    DeviceTensor dagg0 = makeTensor(rt, in_shape, config, agg);
    DeviceTensor dagg1 = makeTensor(rt, in_shape, config, agg);
    DeviceTensor da = makeTensor(rt, map, config, std::vector<float>(map.elements(), 0.5f));
    DeviceTensor disparity(rt, map, config);
    DeviceTensor confidence(rt, map, config);
    regression.enqueue(dagg0, dagg1, da, disparity, &confidence);
    std::vector<float> levels(map.elements());
    for (int p = 0; p < h * w; ++p) levels[p] = static_cast<float>(peak(p));
    // The other levels weigh e^-180 ≈ 0: exact up to fp32 (and fp16 storage) rounding.
    EXPECT_TRUE(allClose(download(rt, disparity), levels, map, storageTolerance(config, {1e-6, 0})))
        << config.name();
    EXPECT_TRUE(allClose(download(rt, confidence), std::vector<float>(map.elements(), 1.0f), map,
                         storageTolerance(config, {1e-6, 0})))
        << config.name();
  }
}

TEST(DisparityRegressionErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  EXPECT_THROW(ops::DisparityRegression(rt, {0}, config), InvalidArgument);

  ops::DisparityRegression regression(rt, {10}, config);
  DeviceTensor agg0(rt, {10, 4, 5}, config);
  DeviceTensor agg1(rt, {10, 4, 5}, config);
  DeviceTensor a(rt, {1, 4, 5}, config);
  DeviceTensor disparity(rt, {1, 4, 5}, config);
  DeviceTensor confidence(rt, {1, 4, 5}, config);
  DeviceTensor unallocated;
  DeviceTensor wrong_d(rt, {9, 4, 5}, config);
  DeviceTensor agg_narrow(rt, {10, 4, 4}, config);
  DeviceTensor map_two(rt, {2, 4, 5}, config);
  DeviceTensor map_small(rt, {1, 3, 5}, config);
  EXPECT_THROW(regression.enqueue(unallocated, agg1, a, disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, unallocated, a, disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, unallocated, disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, unallocated), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, disparity, &unallocated), InvalidArgument);
  EXPECT_THROW(regression.enqueue(wrong_d, agg1, a, disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg_narrow, a, disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, map_two, disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, map_two), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, disparity, &map_small), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, a), InvalidArgument);  // output aliases A
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, disparity, &disparity), InvalidArgument);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, disparity, &a), InvalidArgument);
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {1, 4, 5}, other);
  EXPECT_THROW(regression.enqueue(agg0, agg1, a, other_layout), InvalidArgument);
  regression.enqueue(agg0, agg1, a, disparity, &confidence);  // the valid calls still work
  regression.enqueue(agg0, agg1, a, disparity);
  rt.finish();
}

}  // namespace
}  // namespace banet::test
