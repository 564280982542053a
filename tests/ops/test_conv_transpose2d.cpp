// Tests of ops::ConvTranspose2d (cl_kernels/conv_transpose2d.cl) against the scatter-form
// reference in tests/reference/ref_conv_transpose2d.cpp.
#include "host/ops/conv_transpose2d.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_conv_transpose2d.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct ConvTransposeCase {
  const char* name;
  int cin, cout, k, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;  // where the op writes in a wider output
  int out_channels;    // channels of that output (>= offset + cout)
};

// Both kernel sizes; odd sizes; widths off the tile (TW 4) and on it (the last full tile then
// reaches the row end); channel counts off the block; the network's epilogues: BasicDeconv
// (bias, ReLU6), the hourglass merge (residual, ReLU), spx.0 (bias, no activation) and the
// feature net's cat(deconv(x), skip) (wider output); sigmoid makes any write to a padding
// lane visible (act(0) = 0.5).
const ConvTransposeCase kCases[] = {
    {"k3_basic_deconv", 16, 32, 3, 5, 7, true, Activation::kRelu6, false, 0, 32},
    {"k3_odd_channels_sigmoid", 5, 9, 3, 3, 5, false, Activation::kSigmoid, false, 0, 9},
    {"k3_residual_relu", 12, 8, 3, 3, 4, true, Activation::kRelu, true, 0, 8},
    {"k3_concat_first", 10, 6, 3, 4, 9, true, Activation::kRelu6, false, 0, 14},
    {"k4_spx_bias", 32, 9, 4, 3, 8, true, Activation::kNone, false, 0, 9},
    {"k4_odd_offset_residual", 7, 5, 4, 5, 3, false, Activation::kSigmoid, true, 3, 11},
    {"k4_one_pixel", 3, 4, 4, 1, 1, true, Activation::kNone, false, 0, 4},
    {"k3_one_row", 17, 3, 3, 1, 10, false, Activation::kRelu, false, 2, 5},
};

void PrintTo(const ConvTransposeCase& c, std::ostream* os) {
  *os << c.name;
}

class ConvTranspose2dTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, ConvTransposeCase>> {};

TEST_P(ConvTranspose2dTest, MatchesScatterReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.cin, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 11), config.precision);
  const auto weight = roundToStorage(
      randomValues(static_cast<std::size_t>(c.cin) * c.cout * c.k * c.k, 12), config.precision);
  const auto bias =
      c.bias ? roundToStorage(randomValues(c.cout, 13), config.precision) : std::vector<float>{};
  ops::ConvTranspose2d deconv(rt, {c.cin, c.cout, c.k, c.act}, weight, bias, config);
  const Shape own = deconv.outputShape(in_shape);
  ASSERT_EQ(own, (Shape{c.cout, 2 * c.h, 2 * c.w}));
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape, config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(deconv.enqueue(din, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  deconv.enqueue(din, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, check.output()), check.output()));

  const int output_padding = c.k == 3 ? 1 : 0;
  const auto ref = ref::convTranspose2d(in, in_shape, weight, bias, c.cout, c.k, 2, 1,
                                        output_padding, c.act, check.residualValues());
  ASSERT_EQ(ref.size(), own.elements());
  const auto expected = check.expected(ref);
  // An output pixel sums at most n = cin·4 products (2×2 taps with stride 2) of values in
  // [-1, 1]; fp32 rounding grows like n·2^-24, and 2e-6·n leaves a wide margin over that
  // while a wrong tap or channel errs by ~0.1 or more.
  const double n = static_cast<double>(c.cin) * 4;
  EXPECT_TRUE(
      allClose(got, expected, check.outputShape(), storageTolerance(config, {2e-6 * n, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<ConvTranspose2dTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ConvTranspose2dTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(ConvTranspose2dErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(4 * 8 * 9, 0.1f);
  EXPECT_THROW(ops::ConvTranspose2d(rt, {4, 8, 5, Activation::kNone}, w, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::ConvTranspose2d(rt, {0, 8, 3, Activation::kNone}, w, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::ConvTranspose2d(rt, {4, 8, 4, Activation::kNone}, w, {}, config),
               InvalidArgument);  // k4 needs 4·8·16 weights
  EXPECT_THROW(
      ops::ConvTranspose2d(rt, {4, 8, 3, Activation::kNone}, w, std::vector<float>(3), config),
      InvalidArgument);

  ops::ConvTranspose2d deconv(rt, {4, 8, 3, Activation::kNone}, w, {}, config);
  DeviceTensor in(rt, {4, 3, 5}, config);
  DeviceTensor wrong_c(rt, {5, 3, 5}, config);
  DeviceTensor out(rt, {8, 6, 10}, config);
  DeviceTensor same_size(rt, {8, 3, 5}, config);  // forgot the upsampling
  DeviceTensor unallocated;
  EXPECT_THROW(deconv.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(in, same_size), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 8 > 8 channels
  EXPECT_THROW(deconv.enqueue(in, out, {nullptr, -1}), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(in, unallocated), InvalidArgument);
  DeviceTensor bad_res(rt, {8, 6, 9}, config);
  EXPECT_THROW(deconv.enqueue(in, out, {&bad_res, 0}), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(in, out, {&out, 0}), InvalidArgument);  // residual is the output
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {4, 3, 5}, other);
  EXPECT_THROW(deconv.enqueue(other_layout, out), InvalidArgument);
  DeviceTensor other_out(rt, {8, 6, 10}, other);
  EXPECT_THROW(deconv.enqueue(in, other_out), InvalidArgument);
  deconv.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
