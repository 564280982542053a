// Tests of ops::Conv3d (cl_kernels/conv2d.cl with taps in depth) against
// tests/reference/ref_conv3d.cpp.
#include "host/ops/conv3d.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_conv3d.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct Conv3dCase {
  const char* name;
  int cin, cout, k, stride, d, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;  // where the op writes in a wider output
  int out_channels;    // channels of that output (>= offset + cout)
};

// Odd sizes in every dimension, channel counts off the block, stride 2 on odd sizes and on
// a depth of 1, the 1×1×1 concat-and-squeeze of the hourglass at a channel offset, a
// residual, a one-channel input. Five kernel builds a configuration: cases that differ in
// shape only share one.
const Conv3dCase kCases[] = {
    {"k3_s1_leaky", 8, 16, 3, 1, 4, 5, 7, true, Activation::kLeakyRelu, false, 0, 16},
    {"k3_s1_odd_offset", 3, 5, 3, 1, 2, 6, 5, true, Activation::kLeakyRelu, false, 3, 10},
    {"k3_s2_odd", 5, 9, 3, 2, 5, 7, 9, false, Activation::kLeakyRelu, false, 0, 9},
    {"k3_s2_depth_one", 4, 8, 3, 2, 1, 3, 3, true, Activation::kLeakyRelu, false, 0, 8},
    {"k1_concat_offset", 12, 8, 1, 1, 3, 4, 6, true, Activation::kLeakyRelu, false, 8, 16},
    {"k3_residual", 6, 4, 3, 1, 3, 3, 5, true, Activation::kNone, true, 0, 4},
    // corr_stem: one input channel, its D slices in the lanes (host/tensor/volume.h), D off
    // the block.
    {"k3_one_channel_in", 1, 8, 3, 1, 5, 6, 7, true, Activation::kLeakyRelu, false, 0, 8},
};

void PrintTo(const Conv3dCase& c, std::ostream* os) {
  *os << c.name;
}

class Conv3dTest : public ::testing::TestWithParam<std::tuple<KernelConfig, Conv3dCase>> {};

TEST_P(Conv3dTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const VolumeShape in_shape{c.cin, c.d, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 1), config.precision);
  const std::size_t taps = static_cast<std::size_t>(c.k) * c.k * c.k;
  const auto weight = roundToStorage(
      randomValues(static_cast<std::size_t>(c.cout) * c.cin * taps, 2), config.precision);
  const auto bias =
      c.bias ? roundToStorage(randomValues(c.cout, 3), config.precision) : std::vector<float>{};
  ops::Conv3d conv(rt, {c.cin, c.cout, c.k, c.stride, c.act}, weight, bias, config);
  const VolumeShape own = conv.outputShape(in_shape);
  // A volume's NCDHW values are the NCHW values of its (C, D·H, W) tensor.
  EpilogueCheck check(rt, config, own.planes(), c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape.planes(), config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(conv.enqueue(din, in_shape, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  conv.enqueue(din, in_shape, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, check.output()), check.output()));
  const auto expected = check.expected(ref::conv3d(in, in_shape, weight, bias, c.cout, c.k,
                                                   c.stride, c.act, check.residualValues()));
  // As conv2d: fp32 rounding of a sum of n = cin·k³ products of values in [-1, 1] grows like
  // n·2^-24; 2e-6·n is a wide margin over that, while a wrong tap, slice or channel errs by
  // ~0.1 or more.
  const double n = static_cast<double>(c.cin) * taps;
  EXPECT_TRUE(
      allClose(got, expected, check.outputShape(), storageTolerance(config, {2e-6 * n, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<Conv3dTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, Conv3dTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(Conv3dErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(8 * 4 * 27, 0.1f);
  EXPECT_THROW(ops::Conv3d(rt, {4, 8, 5, 1, Activation::kNone}, w, {}, config), InvalidArgument);
  EXPECT_THROW(ops::Conv3d(rt, {4, 8, 3, 3, Activation::kNone}, w, {}, config), InvalidArgument);
  EXPECT_THROW(ops::Conv3d(rt, {0, 8, 3, 1, Activation::kNone}, w, {}, config), InvalidArgument);
  EXPECT_THROW(
      ops::Conv3d(rt, {4, 8, 3, 1, Activation::kNone}, std::vector<float>(8 * 4 * 9), {}, config),
      InvalidArgument);  // a 2-D conv's weight count
  EXPECT_THROW(ops::Conv3d(rt, {4, 8, 3, 1, Activation::kNone}, w, std::vector<float>(3), config),
               InvalidArgument);

  ops::Conv3d conv(rt, {4, 8, 3, 1, Activation::kNone}, w, {}, config);
  const VolumeShape vin{4, 3, 5, 6};
  DeviceTensor in(rt, vin.planes(), config);
  DeviceTensor out(rt, {8, 15, 6}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(conv.enqueue(in, {5, 3, 5, 6}, out), InvalidArgument);  // channels
  EXPECT_THROW(conv.enqueue(in, {4, 0, 5, 6}, out), InvalidArgument);  // no depth
  EXPECT_THROW(conv.enqueue(in, {4, 4, 5, 6}, out), InvalidArgument);  // 20 rows, not 15
  EXPECT_THROW(conv.enqueue(in, {4, 3, 5, 6}, out, {nullptr, 1}), InvalidArgument);  // 9 > 8
  EXPECT_THROW(conv.enqueue(unallocated, vin, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, vin, unallocated), InvalidArgument);
  DeviceTensor short_out(rt, {8, 10, 6}, config);  // two slices instead of three
  EXPECT_THROW(conv.enqueue(in, vin, short_out), InvalidArgument);
  DeviceTensor bad_res(rt, {8, 15, 5}, config);
  EXPECT_THROW(conv.enqueue(in, vin, out, {&bad_res, 0}), InvalidArgument);
  ops::Conv3d square(rt, {4, 4, 3, 1, Activation::kNone}, std::vector<float>(4 * 4 * 27), {},
                     config);
  DeviceTensor same(rt, vin.planes(), config);
  EXPECT_THROW(square.enqueue(same, vin, same), InvalidArgument);  // in place reads its output
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, vin.planes(), other);
  EXPECT_THROW(conv.enqueue(other_layout, vin, out), InvalidArgument);
  conv.enqueue(in, vin, out);  // and the valid call still works

  // A one-channel output is refused; a one-channel input is its slices as channels.
  EXPECT_THROW(
      ops::Conv3d(rt, {4, 1, 3, 1, Activation::kNone}, std::vector<float>(4 * 27), {}, config),
      InvalidArgument);
  ops::Conv3d stem(rt, {1, 8, 3, 1, Activation::kNone}, std::vector<float>(8 * 27, 0.1f), {},
                   config);
  const VolumeShape one{1, 3, 5, 6};
  DeviceTensor lanes(rt, {3, 5, 6}, config);       // 1×3×5×6 as 3×5×6
  DeviceTensor slices(rt, {1, 3 * 5, 6}, config);  // as a C×(D·H)×W tensor: refused
  EXPECT_THROW(stem.enqueue(slices, one, out), InvalidArgument);
  stem.enqueue(lanes, one, out);
  rt.finish();
}

}  // namespace
}  // namespace banet::test
