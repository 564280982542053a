// Tests of ops::CorrelationVolume (cl_kernels/correlation_volume.cl) against
// tests/reference/ref_correlation_volume.cpp.
#include "host/ops/correlation_volume.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_correlation_volume.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

struct CorrelationCase {
  const char* name;
  int channels, disparities, h, w;
  bool banet_mean;  // m = 1/C as in the checkpoints (BANet-3D's mean), else random weights
};

// D off the block and past the width (all-zero planes), odd sizes, C off the block.
// BANet-3D's 1×D×H×W volume is this D×H×W tensor (host/tensor/volume.h).
const CorrelationCase kCases[] = {
    {"banet_c32_d48", 32, 48, 3, 53, true},
    {"d_past_width", 7, 13, 4, 9, false},
    {"one_channel", 1, 5, 5, 7, false},
    {"c20_d19_odd", 20, 19, 6, 33, false},
    {"single_disparity", 3, 1, 2, 3, false},
    {"banet3d_c48_d19", 48, 19, 3, 29, true},  // D off the block, past x < d
};

void PrintTo(const CorrelationCase& c, std::ostream* os) {
  *os << c.name;
}

class CorrelationVolumeTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, CorrelationCase>> {};

TEST_P(CorrelationVolumeTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.channels, c.h, c.w};
  const auto left = roundToStorage(randomValues(in_shape.elements(), 1), config.precision);
  const auto right = roundToStorage(randomValues(in_shape.elements(), 2), config.precision);
  const auto mean = roundToStorage(c.banet_mean ? std::vector<float>(c.channels, 1.0f / c.channels)
                                                : randomValues(c.channels, 3),
                                   config.precision);
  ops::CorrelationVolume corr(rt, {c.channels, c.disparities}, mean, config);
  const Shape out_shape = corr.outputShape(in_shape);

  // Pre-fill the output so a pixel the kernel skips (such as x < d) would show.
  const auto prefill = roundToStorage(randomValues(out_shape.elements(), 4), config.precision);
  DeviceTensor dleft = makeTensor(rt, in_shape, config, left);
  DeviceTensor dright = makeTensor(rt, in_shape, config, right);
  DeviceTensor dout = makeTensor(rt, out_shape, config, prefill);
  corr.enqueue(dleft, dright, dout);
  const auto got = download(rt, dout);

  const auto expected = ref::correlationVolume(left, right, in_shape, mean, c.disparities);
  // A sum of C products of values in [-1, 1], as in conv2d: fp32 rounding grows like
  // C·2^-24, 2e-6·C leaves a wide margin while a wrong shift or channel errs by ~0.1.
  const double n = c.channels;
  EXPECT_TRUE(allClose(got, expected, out_shape, storageTolerance(config, {2e-6 * n, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<CorrelationVolumeTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, CorrelationVolumeTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(CorrelationVolumeErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> mean(4, 0.25f);
  EXPECT_THROW(ops::CorrelationVolume(rt, {0, 8}, {}, config), InvalidArgument);
  EXPECT_THROW(ops::CorrelationVolume(rt, {4, 0}, mean, config), InvalidArgument);
  EXPECT_THROW(ops::CorrelationVolume(rt, {4, 8}, std::vector<float>(3), config), InvalidArgument);

  ops::CorrelationVolume corr(rt, {4, 8}, mean, config);
  DeviceTensor left(rt, {4, 5, 6}, config);
  DeviceTensor right(rt, {4, 5, 6}, config);
  DeviceTensor out(rt, {8, 5, 6}, config);
  DeviceTensor unallocated;
  DeviceTensor wrong_c(rt, {5, 5, 6}, config);
  DeviceTensor right_narrow(rt, {4, 5, 5}, config);
  DeviceTensor out_small(rt, {8, 4, 6}, config);
  DeviceTensor out_wide(rt, {9, 5, 6}, config);
  EXPECT_THROW(corr.enqueue(unallocated, right, out), InvalidArgument);
  EXPECT_THROW(corr.enqueue(left, unallocated, out), InvalidArgument);
  EXPECT_THROW(corr.enqueue(left, right, unallocated), InvalidArgument);
  EXPECT_THROW(corr.enqueue(wrong_c, right, out), InvalidArgument);
  EXPECT_THROW(corr.enqueue(left, right_narrow, out), InvalidArgument);
  EXPECT_THROW(corr.enqueue(left, right, out_small), InvalidArgument);
  EXPECT_THROW(corr.enqueue(left, right, out_wide), InvalidArgument);
  ops::CorrelationVolume square(rt, {4, 4}, mean, config);
  DeviceTensor both(rt, {4, 5, 6}, config);
  EXPECT_THROW(square.enqueue(both, right, both), InvalidArgument);  // output aliases left
  EXPECT_THROW(square.enqueue(left, both, both), InvalidArgument);   // output aliases right
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {4, 5, 6}, other);
  EXPECT_THROW(corr.enqueue(left, other_layout, out), InvalidArgument);
  corr.enqueue(left, right, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
