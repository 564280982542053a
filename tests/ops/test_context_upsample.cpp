// Tests of ops::ContextUpsample (cl_kernels/context_upsample.cl) against
// tests/reference/ref_context_upsample.cpp.
#include "host/ops/context_upsample.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_context_upsample.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

struct UpsampleCase {
  const char* name;
  int h, w;                    // coarse size; the output is 4h×4w
  float logit_scale;           // logits uniform in [-scale, scale]
  bool narrow_output = false;  // in blocks of 4 lanes whatever the cb (the network's disparity)
};

// Odd coarse sizes, a single coarse pixel (every neighbour but the centre outside), and
// logits whose exp overflows fp32 (e^100) unless the softmax subtracts the maximum.
const UpsampleCase kCases[] = {
    {"h3_w5", 3, 5, 4.0f},
    {"one_coarse_pixel", 1, 1, 4.0f},
    {"h4_w7", 4, 7, 2.0f},
    {"large_logits_pm100", 2, 3, 100.0f},
    {"h3_w5_narrow_out", 3, 5, 4.0f, true},
};

void PrintTo(const UpsampleCase& c, std::ostream* os) {
  *os << c.name;
}

class ContextUpsampleTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, UpsampleCase>> {};

TEST_P(ContextUpsampleTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  ops::ContextUpsample upsample(rt, config, c.narrow_output);
  const Shape coarse{1, c.h, c.w};
  const Shape full = upsample.outputShape(coarse);
  const Shape logit_shape{ops::ContextUpsample::kTaps, full.h, full.w};
  constexpr float kMaxLevel = 47.0f;  // d0 of BANet lies in [0, D − 1]
  const auto d0 =
      roundToStorage(randomValues(coarse.elements(), 1, 0.0f, kMaxLevel), config.precision);
  const float s = c.logit_scale;
  const auto logits =
      roundToStorage(randomValues(logit_shape.elements(), 2, -s, s), config.precision);

  DeviceTensor dd0 = makeTensor(rt, coarse, config, d0);
  DeviceTensor dlogits = makeTensor(rt, logit_shape, config, logits);
  // Pre-filled, so a pixel the kernel skips would show.
  DeviceTensor out = makeTensor(rt, full, c.narrow_output ? narrowLayout(config) : config,
                                roundToStorage(randomValues(full.elements(), 3), config.precision));
  upsample.enqueue(dd0, dlogits, out);

  const auto expected = ref::contextUpsample(d0, coarse, logits);
  // Each softmax weight carries a relative error of a few ulps of |logit − max| ≤ 2·scale;
  // the result is at most 4·47, so 4·47·3e-7·(1 + scale) bounds it with margin (5.7e-3 at
  // ±100, 2.8e-4 at ±4), while a wrong tap or edge mixes in a neighbour ~10 levels away.
  const double abs = 4.0 * kMaxLevel * 3e-7 * (1.0 + s);
  EXPECT_TRUE(allClose(download(rt, out), expected, full, storageTolerance(config, {abs, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<ContextUpsampleTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ContextUpsampleTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(ContextUpsampleErrors, RejectsBadArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  ops::ContextUpsample upsample(rt, config);
  DeviceTensor d0(rt, {1, 3, 5}, config);
  DeviceTensor logits(rt, {9, 12, 20}, config);
  DeviceTensor out(rt, {1, 12, 20}, config);
  DeviceTensor unallocated;
  DeviceTensor d0_two(rt, {2, 3, 5}, config);
  DeviceTensor logits_eight(rt, {8, 12, 20}, config);
  DeviceTensor logits_off(rt, {9, 12, 19}, config);  // not 4× the coarse width
  DeviceTensor out_small(rt, {1, 11, 20}, config);
  DeviceTensor out_two(rt, {2, 12, 20}, config);
  EXPECT_THROW(upsample.enqueue(unallocated, logits, out), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0, unallocated, out), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0, logits, unallocated), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0_two, logits, out), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0, logits_eight, out), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0, logits_off, out), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0, logits, out_small), InvalidArgument);
  EXPECT_THROW(upsample.enqueue(d0, logits, out_two), InvalidArgument);
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {9, 12, 20}, other);
  EXPECT_THROW(upsample.enqueue(d0, other_layout, out), InvalidArgument);
  upsample.enqueue(d0, logits, out);  // and the valid call still works
  rt.finish();
}

// An op built for a narrow output (cb above 4) refuses an output in the config's own block.
TEST(ContextUpsampleErrors, NarrowOutputIsChecked) {
  auto& rt = testRuntime();
  KernelConfig config = rt.defaultConfig();
  config.storage = Storage::kBuffer;
  config.cb = 16;
  ops::ContextUpsample upsample(rt, config, true);
  DeviceTensor d0(rt, {1, 3, 5}, config);
  DeviceTensor logits(rt, {9, 12, 20}, config);
  DeviceTensor wide(rt, {1, 12, 20}, config);
  DeviceTensor narrow(rt, {1, 12, 20}, narrowLayout(config));
  EXPECT_THROW(upsample.enqueue(d0, logits, wide), InvalidArgument);
  upsample.enqueue(d0, logits, narrow);
  rt.finish();
}

}  // namespace
}  // namespace banet::test
