// Tests of ops::ConvTranspose3d (cl_kernels/conv_transpose2d.cl with SLICES 1) against the
// scatter reference tests/reference/ref_conv_transpose3d.cpp.
#include "host/ops/conv_transpose3d.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_conv_transpose3d.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct ConvTranspose3dCase {
  const char* name;
  int cin, cout, d, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;  // where the op writes in a wider output
  int out_channels;    // channels of that output (>= offset + cout)
};

// The hourglass's three: an upconv into the first channels of its concatenation, one at an
// odd offset (images refuse it), the last one to a single channel; odd sizes
// in every dimension, and one voxel (every tap but the centre's parity falls outside).
// Three kernel builds a configuration.
const ConvTranspose3dCase kCases[] = {
    {"upconv_concat_first", 12, 8, 2, 3, 4, true, Activation::kLeakyRelu, false, 0, 16},
    {"odd_offset", 5, 6, 3, 2, 3, false, Activation::kLeakyRelu, false, 3, 10},
    // upconv3: one output channel, written as its 6 slices in the lanes (host/tensor/volume.h:
    // a 6×6×10 tensor, D off the block); with a bias, which the authors' has not.
    {"last_one_channel", 16, 1, 3, 3, 5, true, Activation::kNone, false, 0, 6},
    {"one_voxel_residual", 3, 4, 1, 1, 1, true, Activation::kNone, true, 0, 4},
};

void PrintTo(const ConvTranspose3dCase& c, std::ostream* os) {
  *os << c.name;
}

class ConvTranspose3dTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, ConvTranspose3dCase>> {};

TEST_P(ConvTranspose3dTest, MatchesScatterReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const VolumeShape in_shape{c.cin, c.d, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 21), config.precision);
  const auto weight = roundToStorage(
      randomValues(static_cast<std::size_t>(c.cin) * c.cout * 64, 22), config.precision);
  const auto bias =
      c.bias ? roundToStorage(randomValues(c.cout, 23), config.precision) : std::vector<float>{};
  ops::ConvTranspose3d deconv(rt, {c.cin, c.cout, c.act}, weight, bias, config);
  const VolumeShape own = deconv.outputShape(in_shape);
  ASSERT_EQ(own, (VolumeShape{c.cout, 2 * c.d, 2 * c.h, 2 * c.w}));
  EpilogueCheck check(rt, config, own.planes(), c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape.planes(), config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(deconv.enqueue(din, in_shape, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  deconv.enqueue(din, in_shape, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, check.output()), check.output()));

  const auto ref = ref::convTranspose3d(in, in_shape, weight, bias, c.cout, 4, 2, 1, c.act,
                                        check.residualValues());
  ASSERT_EQ(ref.size(), own.elements());
  // An output voxel sums at most n = cin·8 products (2×2×2 taps with stride 2) of values
  // in [-1, 1]; fp32 rounding grows like n·2^-24, and 2e-6·n leaves a wide margin over
  // that while a wrong tap, slice or channel errs by ~0.1 or more.
  const double n = static_cast<double>(c.cin) * 8;
  EXPECT_TRUE(allClose(got, check.expected(ref), check.outputShape(),
                       storageTolerance(config, {2e-6 * n, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<ConvTranspose3dTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ConvTranspose3dTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(ConvTranspose3dErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(4 * 8 * 64, 0.1f);
  EXPECT_THROW(ops::ConvTranspose3d(rt, {0, 8, Activation::kNone}, w, {}, config), InvalidArgument);
  EXPECT_THROW(ops::ConvTranspose3d(rt, {4, 8, Activation::kNone}, std::vector<float>(4 * 8 * 16),
                                    {}, config),
               InvalidArgument);  // a 2-D k4 weight count
  EXPECT_THROW(
      ops::ConvTranspose3d(rt, {4, 8, Activation::kNone}, w, std::vector<float>(7), config),
      InvalidArgument);

  ops::ConvTranspose3d deconv(rt, {4, 8, Activation::kNone}, w, {}, config);
  const VolumeShape vin{4, 2, 3, 5};
  DeviceTensor in(rt, vin.planes(), config);
  DeviceTensor out(rt, {8, 4 * 6, 10}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(deconv.enqueue(in, {3, 2, 3, 5}, out), InvalidArgument);  // channels
  EXPECT_THROW(deconv.enqueue(in, {4, 3, 3, 5}, out), InvalidArgument);  // 9 rows, not 6
  EXPECT_THROW(deconv.enqueue(in, {4, -2, -3, 5}, out), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(in, vin, out, {nullptr, 4}), InvalidArgument);  // 12 > 8
  EXPECT_THROW(deconv.enqueue(unallocated, vin, out), InvalidArgument);
  EXPECT_THROW(deconv.enqueue(in, vin, unallocated), InvalidArgument);
  DeviceTensor plane_out(rt, {8, 6, 10}, config);  // a 2-D deconv's output: one slice
  EXPECT_THROW(deconv.enqueue(in, vin, plane_out), InvalidArgument);
  DeviceTensor other_layout(rt, vin.planes(), otherLayout(config));
  EXPECT_THROW(deconv.enqueue(other_layout, vin, out), InvalidArgument);
  deconv.enqueue(in, vin, out);  // and the valid call still works

  // A one-channel input is refused; a one-channel output is its slices as channels, whole.
  EXPECT_THROW(
      ops::ConvTranspose3d(rt, {1, 8, Activation::kNone}, std::vector<float>(8 * 64), {}, config),
      InvalidArgument);
  ops::ConvTranspose3d last(rt, {4, 1, Activation::kNone}, std::vector<float>(4 * 64, 0.1f), {},
                            config);
  DeviceTensor lanes(rt, {4, 6, 10}, config);       // 1×4×6×10 as 4×6×10
  DeviceTensor slices(rt, {1, 4 * 6, 10}, config);  // as a C×(D·H)×W tensor: refused
  DeviceTensor wider(rt, {8, 6, 10}, config);       // a wider tensor: refused
  EXPECT_THROW(last.enqueue(in, vin, slices), InvalidArgument);
  EXPECT_THROW(last.enqueue(in, vin, wider), InvalidArgument);
  EXPECT_THROW(last.enqueue(in, vin, lanes, {nullptr, 4}), InvalidArgument);  // an offset
  last.enqueue(in, vin, lanes);
  rt.finish();
}

}  // namespace
}  // namespace banet::test
