// Tests of ops::Conv2d (cl_kernels/conv2d.cl) against tests/reference/ref_conv2d.cpp.
#include "host/ops/conv2d.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_conv2d.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct ConvCase {
  const char* name;
  int cin, cout, k, stride, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;         // where the op writes in a wider output
  int out_channels;           // channels of that output (>= offset + cout)
  bool narrow_input = false;  // in blocks of 4 lanes whatever the cb (the stems' images)
};

// Odd sizes, channel counts off the block, stride 2 on odd sizes, every k and epilogue.
const ConvCase kCases[] = {
    {"k3_s1_relu6", 16, 32, 3, 1, 9, 13, true, Activation::kRelu6, false, 0, 32},
    {"k3_s2_odd", 3, 32, 3, 2, 15, 17, false, Activation::kRelu6, false, 0, 32},
    {"k1_residual", 12, 20, 1, 1, 7, 11, true, Activation::kNone, true, 0, 20},
    {"k5_sigmoid_one_out", 32, 1, 5, 1, 10, 9, false, Activation::kSigmoid, false, 0, 1},
    {"k5_s2_relu", 7, 9, 5, 2, 13, 11, true, Activation::kRelu, false, 0, 9},
    {"k3_offset_concat", 10, 24, 3, 1, 8, 7, true, Activation::kRelu6, false, 24, 48},
    {"k3_odd_offset", 5, 6, 3, 2, 9, 9, true, Activation::kNone, true, 3, 13},
    {"k1_s2", 20, 12, 1, 2, 11, 6, true, Activation::kRelu, false, 0, 12},
    {"k3_s2_narrow_in", 3, 20, 3, 2, 15, 17, true, Activation::kRelu6, false, 0, 20, true},
    // One output channel (conv2d_one_out: lanes over the input channels), a partial input
    // block, stride 2 with a residual, and 1×1 into a wider output.
    {"k3_s2_one_out_residual", 20, 1, 3, 2, 11, 10, true, Activation::kRelu, true, 0, 1},
    {"k1_one_out_offset", 9, 1, 1, 1, 7, 5, true, Activation::kNone, false, 4, 8},
};

void PrintTo(const ConvCase& c, std::ostream* os) {
  *os << c.name;
}

class Conv2dTest : public ::testing::TestWithParam<std::tuple<KernelConfig, ConvCase>> {};

TEST_P(Conv2dTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.cin, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 1), config.precision);
  const auto weight = roundToStorage(
      randomValues(static_cast<std::size_t>(c.cout) * c.cin * c.k * c.k, 2), config.precision);
  const auto bias =
      c.bias ? roundToStorage(randomValues(c.cout, 3), config.precision) : std::vector<float>{};
  ops::Conv2d conv(rt, {c.cin, c.cout, c.k, c.stride, c.act, c.narrow_input}, weight, bias, config);
  const Shape own = conv.outputShape(in_shape);
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape, c.narrow_input ? narrowLayout(config) : config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(conv.enqueue(din, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  conv.enqueue(din, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  const auto expected = check.expected(ref::conv2d(in, in_shape, weight, bias, c.cout, c.k,
                                                   c.stride, c.act, check.residualValues()));
  // fp32 rounding of a sum of n = cin·k² products of values in [-1, 1] grows like n·2^-24;
  // 2e-6·n leaves a wide margin over that while a wrong tap or channel errs by ~0.1 or more.
  const double n = static_cast<double>(c.cin) * c.k * c.k;
  EXPECT_TRUE(
      allClose(got, expected, check.outputShape(), storageTolerance(config, {2e-6 * n, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<Conv2dTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, Conv2dTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(Conv2dErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(8 * 4 * 9, 0.1f);
  EXPECT_THROW(ops::Conv2d(rt, {4, 8, 4, 1, Activation::kNone}, w, {}, config), InvalidArgument);
  EXPECT_THROW(ops::Conv2d(rt, {4, 8, 3, 3, Activation::kNone}, w, {}, config), InvalidArgument);
  EXPECT_THROW(ops::Conv2d(rt, {4, 8, 3, 1, Activation::kNone}, std::vector<float>(5), {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::Conv2d(rt, {4, 8, 3, 1, Activation::kNone}, w, std::vector<float>(3), config),
               InvalidArgument);

  ops::Conv2d conv(rt, {4, 8, 3, 1, Activation::kNone}, w, {}, config);
  DeviceTensor in(rt, {4, 6, 6}, config);
  DeviceTensor wrong_c(rt, {5, 6, 6}, config);
  DeviceTensor out(rt, {8, 6, 6}, config);
  DeviceTensor small(rt, {8, 5, 6}, config);
  DeviceTensor narrow(rt, {8, 6, 6}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(conv.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, small), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 8 > 8 channels
  EXPECT_THROW(conv.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, unallocated), InvalidArgument);
  DeviceTensor bad_res(rt, {8, 6, 5}, config);
  EXPECT_THROW(conv.enqueue(in, out, {&bad_res, 0}), InvalidArgument);
  DeviceTensor same(rt, {4, 6, 6}, config);
  ops::Conv2d square(rt, {4, 4, 3, 1, Activation::kNone}, std::vector<float>(4 * 4 * 9), {},
                     config);
  EXPECT_THROW(square.enqueue(same, same), InvalidArgument);  // in-place would read its output
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {4, 6, 6}, other);
  EXPECT_THROW(conv.enqueue(other_layout, out), InvalidArgument);
  conv.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

// A narrow input has at most 4 channels, in blocks of 4 lanes: a conv built for one refuses
// more channels, and (with a channel block above 4) an input in the config's own block.
TEST(Conv2dErrors, NarrowInputIsCheckedAtBuildAndEnqueue) {
  auto& rt = testRuntime();
  KernelConfig config = rt.defaultConfig();
  config.storage = Storage::kBuffer;
  config.cb = 16;
  EXPECT_THROW(ops::Conv2d(rt, {5, 8, 3, 1, Activation::kNone, true}, std::vector<float>(5 * 8 * 9),
                           {}, config),
               InvalidArgument);
  ops::Conv2d conv(rt, {3, 8, 3, 1, Activation::kNone, true}, std::vector<float>(3 * 8 * 9), {},
                   config);
  DeviceTensor wide(rt, {3, 6, 6}, config);
  DeviceTensor narrow(rt, {3, 6, 6}, narrowLayout(config));
  DeviceTensor out(rt, {8, 6, 6}, config);
  EXPECT_THROW(conv.enqueue(wide, out), InvalidArgument);
  conv.enqueue(narrow, out);
  rt.finish();
}

}  // namespace
}  // namespace banet::test
