// Tests of ops::DepthwiseConv3x3 (cl_kernels/depthwise_conv.cl) against
// tests/reference/ref_depthwise_conv.cpp.
#include "host/ops/depthwise_conv.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_depthwise_conv.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct DepthwiseCase {
  const char* name;
  int channels, stride, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;  // where the op writes in a wider output
  int out_channels;    // channels of that output (>= offset + channels)
  int tile_width = 0;  // 0: the op's default
};

// Widths with interior tiles and partial edge tiles, widths of whole tiles (the last tile's
// window ends exactly at the row's end: 16 for stride 1, 15 for stride 2), widths under one
// tile, stride 2 on odd and even sizes, channel counts off the block, every epilogue, and
// non-default tile widths.
const DepthwiseCase kCases[] = {
    {"s1_relu6", 16, 1, 9, 13, true, Activation::kRelu6, false, 0, 16},
    {"s2_odd", 20, 2, 15, 17, false, Activation::kRelu6, false, 0, 20},
    {"s2_even_residual", 12, 2, 8, 10, true, Activation::kNone, true, 0, 12},
    {"s1_sigmoid_narrow", 3, 1, 5, 3, true, Activation::kSigmoid, false, 0, 3},
    {"s1_relu_one_pixel", 9, 1, 1, 1, true, Activation::kRelu, true, 0, 9},
    {"s1_offset_concat", 10, 1, 7, 11, true, Activation::kRelu6, false, 24, 40},
    {"s2_odd_offset", 5, 2, 9, 9, true, Activation::kNone, true, 3, 13},
    {"s1_whole_tiles", 8, 1, 4, 16, true, Activation::kRelu6, false, 0, 8},
    {"s2_whole_tiles", 4, 2, 5, 15, false, Activation::kNone, true, 0, 4},
    {"s1_tile3_relu6", 7, 1, 3, 14, true, Activation::kRelu6, true, 0, 7, 3},
    {"s2_tile8", 9, 2, 6, 21, true, Activation::kRelu, false, 0, 9, 8},
};

void PrintTo(const DepthwiseCase& c, std::ostream* os) {
  *os << c.name;
}

class DepthwiseConvTest : public ::testing::TestWithParam<std::tuple<KernelConfig, DepthwiseCase>> {
};

TEST_P(DepthwiseConvTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.channels, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 1), config.precision);
  const auto weight =
      roundToStorage(randomValues(static_cast<std::size_t>(c.channels) * 9, 2), config.precision);
  const auto bias =
      c.bias ? roundToStorage(randomValues(c.channels, 3), config.precision) : std::vector<float>{};
  ops::DepthwiseConv3x3 conv(rt, {c.channels, c.stride, c.act}, weight, bias, config, c.tile_width);
  const Shape own = conv.outputShape(in_shape);
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape, config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(conv.enqueue(din, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  conv.enqueue(din, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  const auto expected = check.expected(
      ref::depthwiseConv3x3(in, in_shape, weight, bias, c.stride, c.act, check.residualValues()));
  // At most 9 products of values in [-1, 1] plus bias and residual: fp32 rounding stays near
  // 11·2^-24 ≈ 7e-7, so 2e-5 is a wide margin while a dropped tap errs by ~0.1 or more.
  EXPECT_TRUE(allClose(got, expected, check.outputShape(), storageTolerance(config, {2e-5, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<DepthwiseConvTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, DepthwiseConvTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(DepthwiseConvErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(8 * 9, 0.1f);
  EXPECT_THROW(ops::DepthwiseConv3x3(rt, {0, 1, Activation::kNone}, {}, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::DepthwiseConv3x3(rt, {8, 3, Activation::kNone}, w, {}, config),
               InvalidArgument);
  EXPECT_THROW(
      ops::DepthwiseConv3x3(rt, {8, 1, Activation::kNone}, std::vector<float>(8 * 8), {}, config),
      InvalidArgument);
  EXPECT_THROW(
      ops::DepthwiseConv3x3(rt, {8, 1, Activation::kNone}, w, std::vector<float>(7), config),
      InvalidArgument);
  EXPECT_THROW(ops::DepthwiseConv3x3(rt, {8, 1, Activation::kNone}, w, {}, config, 17),
               InvalidArgument);
  EXPECT_THROW(ops::DepthwiseConv3x3(rt, {8, 1, Activation::kNone}, w, {}, config, -1),
               InvalidArgument);

  ops::DepthwiseConv3x3 conv(rt, {8, 2, Activation::kNone}, w, {}, config);
  DeviceTensor in(rt, {8, 7, 7}, config);
  DeviceTensor wrong_c(rt, {5, 7, 7}, config);
  DeviceTensor out(rt, {8, 4, 4}, config);
  DeviceTensor unstrided(rt, {8, 7, 7}, config);  // stride 2 halves the size
  DeviceTensor unallocated;
  EXPECT_THROW(conv.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, unstrided), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 8 > 8 channels
  EXPECT_THROW(conv.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, unallocated), InvalidArgument);
  DeviceTensor bad_res(rt, {8, 4, 3}, config);
  EXPECT_THROW(conv.enqueue(in, out, {&bad_res, 0}), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, out, {&out, 0}), InvalidArgument);  // residual aliases output
  ops::DepthwiseConv3x3 same_size(rt, {8, 1, Activation::kNone}, w, {}, config);
  EXPECT_THROW(same_size.enqueue(in, in), InvalidArgument);  // in-place would read its output
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {8, 7, 7}, other);
  EXPECT_THROW(conv.enqueue(other_layout, out), InvalidArgument);
  conv.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
