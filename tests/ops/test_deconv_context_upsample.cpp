// Tests of ops::DeconvContextUpsample (cl_kernels/conv_transpose2d.cl, CONTEXT_UPSAMPLE)
// against the naive references of its two parts (tests/reference/ref_conv_transpose2d.cpp,
// ref_context_upsample.cpp) and against the two device ops it fuses.
#include "host/ops/deconv_context_upsample.h"

#include <gtest/gtest.h>

#include "host/ops/context_upsample.h"
#include "host/ops/conv_transpose2d.h"
#include "host/runtime/cl_error.h"
#include "tests/reference/ref_context_upsample.h"
#include "tests/reference/ref_conv_transpose2d.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using Op = ops::DeconvContextUpsample;

struct HeadCase {
  const char* name;
  int h, w;            // coarse size: the features are 2h×2w, the output 4h×4w
  int cin;             // feature channels
  float weight_scale;  // weights uniform in [-scale, scale]
  bool narrow_output;
};

// BANet-2D's 64 channels with a narrow output; channels off every block (9, 20); a single
// coarse pixel (every neighbour outside the map); logits large enough to need the max
// subtraction (weights ±1 over 80 products).
const HeadCase kCases[] = {
    {"h3_w5_c64_narrow", 3, 5, 64, 0.1f, true},
    {"one_coarse_pixel_c9", 1, 1, 9, 0.1f, false},
    {"h2_w3_c20_large_logits", 2, 3, 20, 1.0f, false},
};

void PrintTo(const HeadCase& c, std::ostream* os) {
  *os << c.name;
}

class DeconvContextUpsampleTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, HeadCase>> {};

TEST_P(DeconvContextUpsampleTest, MatchesReferenceAndTheUnfusedPair) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape coarse{1, c.h, c.w}, features{c.cin, 2 * c.h, 2 * c.w};
  const Shape full{1, 4 * c.h, 4 * c.w}, logit_shape{Op::kTaps, full.h, full.w};
  constexpr float kMaxLevel = 47.0f;  // d0 of BANet lies in [0, D − 1]
  const Precision p = config.precision;
  const auto x = roundToStorage(randomValues(features.elements(), 1), p);
  const auto d0 = roundToStorage(randomValues(coarse.elements(), 2, 0.0f, kMaxLevel), p);
  const float s = c.weight_scale;
  const auto weight =
      roundToStorage(randomValues(static_cast<std::size_t>(c.cin) * Op::kTaps * 16, 3, -s, s), p);
  const auto bias = roundToStorage(randomValues(Op::kTaps, 4, -s, s), p);

  Op head(rt, {c.cin, c.narrow_output}, weight, bias, config);
  DeviceTensor dx = makeTensor(rt, features, config, x);
  DeviceTensor dd0 = makeTensor(rt, coarse, config, d0);
  const KernelConfig out_layout = c.narrow_output ? narrowLayout(config) : config;
  // Pre-filled, so a pixel the kernel skips would show.
  DeviceTensor out =
      makeTensor(rt, full, out_layout, roundToStorage(randomValues(full.elements(), 5), p));
  head.enqueue(dx, dd0, out);
  const auto got = download(rt, out);

  // The naive pair, with the logits rounded as the unfused op stores them.
  const auto logits = roundToStorage(ref::convTranspose2d(x, features, weight, bias, Op::kTaps, 4,
                                                          2, 1, 0, ops::Activation::kNone),
                                     p);
  const auto expected = ref::contextUpsample(d0, coarse, logits);
  // A logit is a sum of n = 4·cin products of |x| <= 1, |w| <= s: the conv tests' bound
  // 2e-6·n·s for its fp32 error. A logit moved by e moves each softmax weight by at most 2e
  // relative, so the mix of values in [0, 4·47] by 4·47·2e; plus the context upsampling's
  // own bound (test_context_upsample.cpp) for logits within ±n·s. A wrong tap or block moves
  // a logit by ~s, the output by whole pixels.
  const double n = 4.0 * c.cin;
  const double logit_error = 2e-6 * n * s;
  const double abs = 4.0 * kMaxLevel * (2 * logit_error + 3e-7 * (1.0 + n * s));
  EXPECT_TRUE(allClose(got, expected, full, storageTolerance(config, {abs, 1e-5})));

  // The two device ops it fuses give the same bits: the logits come out of the same
  // accumulation order, rounded as their store rounds them, and the softmax is the same
  // arithmetic (context_upsample.cl takes exp lane by lane for that). Half images are the
  // exception: a driver may round their stores otherwise than to nearest (rusticl rounds
  // toward zero, test_support.cpp), which the naive check above bounds.
  if (config.storage == Storage::kImage && config.halfStorage()) return;
  ops::ConvTranspose2d deconv(rt, {c.cin, Op::kTaps, 4, ops::Activation::kNone}, weight, bias,
                              config);
  ops::ContextUpsample upsample(rt, config);
  DeviceTensor dlogits(rt, logit_shape, config);
  DeviceTensor unfused(rt, full, config);
  deconv.enqueue(dx, dlogits);
  upsample.enqueue(dd0, dlogits, unfused);
  EXPECT_TRUE(allClose(got, download(rt, unfused), full, {0.0, 0.0}));
}

std::string caseName(const ::testing::TestParamInfo<DeconvContextUpsampleTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, DeconvContextUpsampleTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(DeconvContextUpsampleErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(8 * 9 * 16, 0.1f);
  EXPECT_THROW(Op(rt, {0}, {}, {}, config), InvalidArgument);
  EXPECT_THROW(Op(rt, {8}, std::vector<float>(8 * 9 * 9), {}, config), InvalidArgument);  // k3
  EXPECT_THROW(Op(rt, {8}, w, std::vector<float>(8), config), InvalidArgument);
  Op head(rt, {8}, w, {}, config);
  DeviceTensor features(rt, {8, 6, 10}, config);
  DeviceTensor d0(rt, {1, 3, 5}, config);
  DeviceTensor out(rt, {1, 12, 20}, config);
  DeviceTensor unallocated;
  DeviceTensor features_seven(rt, {7, 6, 10}, config);
  DeviceTensor features_off(rt, {8, 6, 9}, config);  // not twice the coarse width
  DeviceTensor d0_two(rt, {2, 3, 5}, config);
  DeviceTensor out_small(rt, {1, 11, 20}, config);
  DeviceTensor out_two(rt, {2, 12, 20}, config);
  EXPECT_THROW(head.enqueue(unallocated, d0, out), InvalidArgument);
  EXPECT_THROW(head.enqueue(features, unallocated, out), InvalidArgument);
  EXPECT_THROW(head.enqueue(features, d0, unallocated), InvalidArgument);
  EXPECT_THROW(head.enqueue(features_seven, d0, out), InvalidArgument);
  EXPECT_THROW(head.enqueue(features_off, d0, out), InvalidArgument);
  EXPECT_THROW(head.enqueue(features, d0_two, out), InvalidArgument);
  EXPECT_THROW(head.enqueue(features, d0, out_small), InvalidArgument);
  EXPECT_THROW(head.enqueue(features, d0, out_two), InvalidArgument);
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {8, 6, 10}, other);
  EXPECT_THROW(head.enqueue(other_layout, d0, out), InvalidArgument);
  if (config.storage == Storage::kBuffer && config.cb > 4) {  // a narrow one wants a narrow out
    Op narrow_head(rt, {8, true}, w, {}, config);
    EXPECT_THROW(narrow_head.enqueue(features, d0, out), InvalidArgument);
  }
  head.enqueue(features, d0, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
