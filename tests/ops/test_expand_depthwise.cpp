// Tests of ops::ExpandDepthwise (cl_kernels/expand_depthwise.cl) against the naive references
// of its two layers (tests/reference/ref_pointwise_conv.cpp, ref_depthwise_conv.cpp), and
// against the two unfused ops, which it must equal bit for bit where the storage rounds as
// the kernel does.
#include "host/ops/expand_depthwise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host/ops/depthwise_conv.h"
#include "host/ops/pointwise_conv.h"
#include "host/runtime/cl_error.h"
#include "tests/reference/ref_depthwise_conv.h"
#include "tests/reference/ref_pointwise_conv.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;

struct ExpandDepthwiseCase {
  const char* name;
  int cin, hidden, stride, h, w;
  Activation expand_act, act;
  bool residual;
  int channel_offset;  // where the op writes in a wider output
  int out_channels;    // channels of that output (>= offset + hidden)
  int tile_width = 0;  // 0: the op's default
};

// The network's shapes (ReLU6 twice, expansion 4 and 6, stride 1 and 2) on odd sizes with
// partial edge tiles; hidden and cin off the block; a one-pixel image (every tap but the
// centre is padding) and a width under one tile; an offset into a wider output; a residual
// with ReLU then no activation; a sigmoid expansion, whose padding lanes are not zero
// (sigmoid(0) = 0.5) and must not leak; non-default tiles. Cases share kernel
// specialisations (stride, tile, activations, residual) where they can: each distinct one is
// a program build, which dominates this test's time on PoCL, rusticl and Oclgrind.
const ExpandDepthwiseCase kCases[] = {
    {"mv2_s1", 8, 32, 1, 9, 13, Activation::kRelu6, Activation::kRelu6, false, 0, 32},
    {"one_pixel", 4, 12, 1, 1, 1, Activation::kRelu6, Activation::kRelu6, false, 0, 12},
    {"offset_concat", 8, 12, 1, 6, 7, Activation::kRelu6, Activation::kRelu6, false, 4, 20},
    {"ir_s2_odd", 6, 36, 2, 11, 15, Activation::kRelu6, Activation::kRelu6, false, 0, 36},
    {"s2_even", 5, 20, 2, 8, 10, Activation::kRelu6, Activation::kRelu6, false, 0, 20},
    {"residual_tile3", 3, 9, 1, 5, 14, Activation::kRelu, Activation::kNone, true, 0, 9, 3},
    {"sigmoid_s2_tile8", 16, 10, 2, 7, 21, Activation::kSigmoid, Activation::kRelu6, false, 0, 10,
     8},
};

void PrintTo(const ExpandDepthwiseCase& c, std::ostream* os) {
  *os << c.name;
}

// A case's input and weights, in the storage precision as a network layer would hold them.
struct Inputs {
  Shape shape;
  std::vector<float> in, expand, expand_bias, depthwise, depthwise_bias;
};

Inputs makeInputs(const ExpandDepthwiseCase& c, Precision precision) {
  const auto hidden = static_cast<std::size_t>(c.hidden);
  const Shape shape{c.cin, c.h, c.w};
  return {shape,
          roundToStorage(randomValues(shape.elements(), 1), precision),
          roundToStorage(randomValues(hidden * c.cin, 2), precision),
          roundToStorage(randomValues(hidden, 3), precision),
          roundToStorage(randomValues(hidden * 9, 4), precision),
          roundToStorage(randomValues(hidden, 5), precision)};
}

ops::ExpandDepthwise makeOp(runtime::Runtime& rt, const ExpandDepthwiseCase& c, const Inputs& x,
                            const KernelConfig& config) {
  return ops::ExpandDepthwise(rt, {c.cin, c.hidden, c.stride, c.expand_act, c.act}, x.expand,
                              x.expand_bias, x.depthwise, x.depthwise_bias, config, c.tile_width);
}

class ExpandDepthwiseTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, ExpandDepthwiseCase>> {};

TEST_P(ExpandDepthwiseTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Inputs x = makeInputs(c, config.precision);
  const ops::ExpandDepthwise op = makeOp(rt, c, x, config);
  const Shape own = op.outputShape(x.shape);
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, x.shape, config, x.in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(op.enqueue(din, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  op.enqueue(din, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  // The expanded tensor as the unfused network stores it: in the storage precision.
  const auto expanded = roundToStorage(
      ref::pointwiseConv(x.in, x.shape, x.expand, x.expand_bias, c.hidden, c.expand_act),
      config.precision);
  const auto expected = check.expected(
      ref::depthwiseConv3x3(expanded, {c.hidden, c.h, c.w}, x.depthwise, x.depthwise_bias, c.stride,
                            c.act, check.residualValues()));
  // fp32: the expansion is a cin-deep sum of products in [-1, 1] (error ~cin·2^-24) that is
  // at most cin + 1 in size, and 9 taps weigh it, so 2e-6·(cin + 9) is a wide margin while a
  // dropped tap or channel errs by ~0.1. With fp16 storage the kernel rounds its expanded
  // values to half as the reference does, but from its own fp32 sum: where the two fall on
  // either side of a rounding boundary they differ by one half ulp (2^-10 relative), which
  // the 9 taps (|w| <= 1) carry into the output: 9·max|e|·2^-10 more.
  double abs = 2e-6 * (c.cin + 9);
  if (config.precision != Precision::kF32) {
    double max_e = 0;
    for (float e : expanded) max_e = std::max(max_e, static_cast<double>(std::fabs(e)));
    abs += 9.0 * max_e / 1024.0;
  }
  EXPECT_TRUE(allClose(got, expected, check.outputShape(), storageTolerance(config, {abs, 1e-5})));
}

// The fusion must not change the network's numbers: with buffer storage (stores round to
// nearest, as ROUND_TO_STORAGE) the fused op equals the expansion and depthwise ops run one
// after the other, bit for bit. (rusticl's write_imagef to half images rounds toward zero,
// so image storage is left to the reference test above.)
TEST_P(ExpandDepthwiseTest, EqualsTheTwoUnfusedOpsBitForBit) {
  const auto& [config, c] = GetParam();
  if (config.storage == Storage::kImage) GTEST_SKIP() << "image stores may round otherwise";
  auto& rt = testRuntime();
  const Inputs x = makeInputs(c, config.precision);
  const ops::ExpandDepthwise fused = makeOp(rt, c, x, config);
  ops::PointwiseConv expand(rt, {c.cin, c.hidden, c.expand_act}, x.expand, x.expand_bias, config);
  ops::DepthwiseConv3x3 depthwise(rt, {c.hidden, c.stride, c.act}, x.depthwise, x.depthwise_bias,
                                  config, fused.tileWidth());
  const Shape own = fused.outputShape(x.shape);
  DeviceTensor din = makeTensor(rt, x.shape, config, x.in);
  DeviceTensor expanded(rt, {c.hidden, c.h, c.w}, config);
  DeviceTensor unfused(rt, own, config);
  DeviceTensor out(rt, own, config);
  expand.enqueue(din, expanded);
  depthwise.enqueue(expanded, unfused);
  fused.enqueue(din, out);
  EXPECT_TRUE(bitIdentical(download(rt, out), download(rt, unfused)));
}

std::string caseName(const ::testing::TestParamInfo<ExpandDepthwiseTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ExpandDepthwiseTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(ExpandDepthwiseErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> we(16 * 4, 0.1f), wd(16 * 9, 0.1f);
  const ops::ExpandDepthwiseDesc desc{4, 16, 1, Activation::kRelu6, Activation::kRelu6};
  ops::ExpandDepthwiseDesc no_cin = desc;
  no_cin.cin = 0;
  ops::ExpandDepthwiseDesc stride3 = desc;
  stride3.stride = 3;
  EXPECT_THROW(ops::ExpandDepthwise(rt, no_cin, {}, {}, wd, {}, config), InvalidArgument);
  EXPECT_THROW(ops::ExpandDepthwise(rt, stride3, we, {}, wd, {}, config), InvalidArgument);
  EXPECT_THROW(ops::ExpandDepthwise(rt, desc, std::vector<float>(15 * 4), {}, wd, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::ExpandDepthwise(rt, desc, we, std::vector<float>(15), wd, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::ExpandDepthwise(rt, desc, we, {}, std::vector<float>(16 * 8), {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::ExpandDepthwise(rt, desc, we, {}, wd, std::vector<float>(17), config),
               InvalidArgument);
  EXPECT_THROW(ops::ExpandDepthwise(rt, desc, we, {}, wd, {}, config, 17), InvalidArgument);

  ops::ExpandDepthwise op(rt, desc, we, {}, wd, {}, config);
  DeviceTensor in(rt, {4, 6, 7}, config);
  DeviceTensor wrong_c(rt, {5, 6, 7}, config);
  DeviceTensor out(rt, {16, 6, 7}, config);
  DeviceTensor wrong_size(rt, {16, 3, 4}, config);  // a stride-2 output
  DeviceTensor unallocated;
  EXPECT_THROW(op.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, wrong_size), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 16 > 16 channels
  EXPECT_THROW(op.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, unallocated), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, out, {&out, 0}), InvalidArgument);  // residual aliases output
}

}  // namespace
}  // namespace banet::test
