// Tests of ops::PointwiseConv (cl_kernels/pointwise_conv.cl) against the Eigen matrix product
// in tests/reference/ref_pointwise_conv.cpp.
#include "host/ops/pointwise_conv.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_pointwise_conv.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct PointwiseCase {
  const char* name;
  int cin, cout, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;       // where the op writes in a wider output
  int out_channels;         // channels of that output (>= offset + cout)
  ops::PointwiseTile tile;  // {0, 0}: the default for the config
};

// H·W mostly not a multiple of the tile (tiles cross rows, the last one is partial), channel
// counts off the block, output block counts off OB, every epilogue, and non-default tiles.
const PointwiseCase kCases[] = {
    {"relu6", 16, 32, 9, 13, true, Activation::kRelu6, false, 0, 32, {}},
    {"residual_odd_c", 12, 20, 7, 11, true, Activation::kNone, true, 0, 20, {}},
    {"sigmoid_one_out", 37, 1, 5, 7, false, Activation::kSigmoid, false, 0, 1, {}},
    {"relu_one_in", 1, 9, 6, 5, true, Activation::kRelu, false, 0, 9, {}},
    {"tiny_image", 8, 24, 1, 3, true, Activation::kRelu6, true, 0, 24, {}},
    {"offset_concat", 10, 24, 8, 7, true, Activation::kRelu6, false, 24, 48, {}},
    {"odd_offset", 5, 6, 9, 9, true, Activation::kNone, true, 3, 13, {}},
    {"tile5x3_wide", 70, 52, 5, 9, true, Activation::kRelu6, true, 0, 52, {5, 3}},
    {"whole_tiles", 24, 16, 4, 8, false, Activation::kNone, false, 0, 16, {}},
    {"tile1x1", 9, 17, 3, 5, false, Activation::kRelu, false, 2, 21, {1, 1}},
    // The AVX-512 defaults (defaultPointwiseTile): whole tiles through one pointer, then a
    // partial one (63 = 10 x 6 + 3 and 55 = 6 x 8 + 7 pixels).
    {"tile6x2", 40, 64, 7, 9, true, Activation::kRelu6, true, 0, 64, {6, 2}},
    {"tile8x1", 33, 48, 5, 11, true, Activation::kNone, false, 5, 56, {8, 1}},
};

void PrintTo(const PointwiseCase& c, std::ostream* os) {
  *os << c.name;
}

class PointwiseConvTest : public ::testing::TestWithParam<std::tuple<KernelConfig, PointwiseCase>> {
};

TEST_P(PointwiseConvTest, MatchesEigenReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.cin, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 1), config.precision);
  const auto weight =
      roundToStorage(randomValues(static_cast<std::size_t>(c.cout) * c.cin, 2), config.precision);
  const auto bias =
      c.bias ? roundToStorage(randomValues(c.cout, 3), config.precision) : std::vector<float>{};
  ops::PointwiseConv conv(rt, {c.cin, c.cout, c.act}, weight, bias, config, c.tile);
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
      ref::pointwiseConv(in, in_shape, weight, bias, c.cout, c.act, check.residualValues()));
  // fp32 rounding of a sum of n = cin products of values in [-1, 1] grows like n·2^-24;
  // 2e-6·n leaves a wide margin over that while a wrong channel or pixel errs by ~0.1 or more.
  const double n = static_cast<double>(c.cin);
  EXPECT_TRUE(
      allClose(got, expected, check.outputShape(), storageTolerance(config, {2e-6 * n, 1e-5})));
}

std::string caseName(const ::testing::TestParamInfo<PointwiseConvTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, PointwiseConvTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(PointwiseConvTile, FollowsTheDevicesRegisters) {
  KernelConfig cpu16;
  cpu16.cb = 16;
  cpu16.tiles = TileClass::kCpu;
  KernelConfig cpu8 = cpu16;
  cpu8.cb = 8;
  KernelConfig gpu = cpu16;
  gpu.tiles = TileClass::kGpu;
  auto tile = [](const KernelConfig& c, cl_uint width, int cout) {
    const ops::PointwiseTile t = ops::defaultPointwiseTile(c, width, cout);
    return std::to_string(t.width) + "x" + std::to_string(t.out_blocks);
  };
  EXPECT_EQ(tile(cpu16, 8, 64), "4x1");  // AVX2: a float16 is two of 16 registers
  EXPECT_EQ(tile(cpu8, 8, 64), "4x2");
  EXPECT_EQ(tile(cpu16, 16, 64), "6x2");  // AVX-512: 12 chains, 4 blocks in 2 groups
  EXPECT_EQ(tile(cpu16, 16, 48), "8x1");  // 3 blocks: no group of 2 half empty
  EXPECT_EQ(tile(cpu16, 16, 17), "6x2");  // 2 blocks (17 channels round up)
  EXPECT_EQ(tile(cpu8, 16, 64), "4x2");
  EXPECT_EQ(tile(gpu, 16, 64), "2x1");
}

TEST(PointwiseConvErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> w(8 * 4, 0.1f);
  EXPECT_THROW(ops::PointwiseConv(rt, {0, 8, Activation::kNone}, {}, {}, config), InvalidArgument);
  EXPECT_THROW(ops::PointwiseConv(rt, {4, 8, Activation::kNone}, std::vector<float>(5), {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::PointwiseConv(rt, {4, 8, Activation::kNone}, w, std::vector<float>(3), config),
               InvalidArgument);
  EXPECT_THROW(ops::PointwiseConv(rt, {4, 8, Activation::kNone}, w, {}, config, {0, 2}),
               InvalidArgument);
  EXPECT_THROW(ops::PointwiseConv(rt, {4, 8, Activation::kNone}, w, {}, config, {4, 5}),
               InvalidArgument);

  ops::PointwiseConv conv(rt, {4, 8, Activation::kNone}, w, {}, config);
  DeviceTensor in(rt, {4, 6, 6}, config);
  DeviceTensor wrong_c(rt, {5, 6, 6}, config);
  DeviceTensor out(rt, {8, 6, 6}, config);
  DeviceTensor transposed(rt, {8, 4, 9}, config);  // same H·W, other image
  DeviceTensor unallocated;
  EXPECT_THROW(conv.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, transposed), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 8 > 8 channels
  EXPECT_THROW(conv.enqueue(in, out, {nullptr, -1}), InvalidArgument);
  EXPECT_THROW(conv.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, unallocated), InvalidArgument);
  DeviceTensor bad_res(rt, {8, 6, 5}, config);
  EXPECT_THROW(conv.enqueue(in, out, {&bad_res, 0}), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, out, {&out, 0}), InvalidArgument);  // residual aliases output
  ops::PointwiseConv square(rt, {4, 4, Activation::kNone}, std::vector<float>(4 * 4), {}, config);
  DeviceTensor same(rt, {4, 6, 6}, config);
  EXPECT_THROW(square.enqueue(same, same), InvalidArgument);  // in-place would read its output
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {4, 6, 6}, other);
  EXPECT_THROW(conv.enqueue(other_layout, out), InvalidArgument);
  conv.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
