// Tests of ops::DepthwiseProject (cl_kernels/depthwise_conv.cl, kernel depthwise_project) against
// the naive references of its two layers (tests/reference/ref_depthwise_conv.cpp,
// ref_pointwise_conv.cpp), and against the two unfused ops, which it must equal bit for bit where
// the storage rounds as the kernel does.
#include "host/ops/depthwise_project.h"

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

struct DepthwiseProjectCase {
  const char* name;
  int hidden, cout, stride, h, w;
  Activation dw_act, act;
  bool residual;
  int channel_offset;                   // where the op writes in a wider output
  int out_channels;                     // channels of that output (>= offset + cout)
  ops::DepthwiseProjectTile tile = {};  // zeros: the op's default
};

// The network's shapes (ReLU6 then no activation with a residual, expansion 4 and 6, stride
// 1 and 2) on odd sizes with partial edge tiles; hidden and cout off the block; more output
// blocks than one group holds (groups that each recompute the depthwise conv, the last one
// partial); a one-pixel image (every tap but the centre is padding) and a width under one
// tile; an offset into a wider output; a sigmoid after the depthwise conv, whose padding
// lanes are not zero (sigmoid(0) = 0.5) and must not leak into the projection; non-default
// tiles. Cases share kernel specialisations where they can: each distinct one is a program
// build, which dominates this test's time on PoCL, rusticl and Oclgrind.
const DepthwiseProjectCase kCases[] = {
    {"mv2_residual", 32, 8, 1, 9, 13, Activation::kRelu6, Activation::kNone, true, 0, 8},
    {"one_pixel", 12, 4, 1, 1, 1, Activation::kRelu6, Activation::kNone, false, 0, 4},
    {"offset_concat", 12, 8, 1, 6, 7, Activation::kRelu6, Activation::kNone, false, 4, 20},
    {"ir_s2_odd", 36, 6, 2, 11, 15, Activation::kRelu6, Activation::kNone, false, 0, 6},
    {"many_groups", 20, 40, 1, 5, 9, Activation::kRelu6, Activation::kRelu, false, 0, 40},
    {"sigmoid_tile3x3",
     10,
     21,
     2,
     7,
     21,
     Activation::kSigmoid,
     Activation::kRelu6,
     false,
     0,
     21,
     {3, 3}},
    {"residual_tile1x1",
     24,
     9,
     1,
     5,
     14,
     Activation::kRelu6,
     Activation::kNone,
     true,
     0,
     9,
     {1, 1}},
};

void PrintTo(const DepthwiseProjectCase& c, std::ostream* os) {
  *os << c.name;
}

// A case's input and weights, in the storage precision as a network layer would hold them.
struct Inputs {
  Shape shape;
  std::vector<float> in, depthwise, depthwise_bias, project, project_bias;
};

Inputs makeInputs(const DepthwiseProjectCase& c, Precision precision) {
  const auto hidden = static_cast<std::size_t>(c.hidden);
  const Shape shape{c.hidden, c.h, c.w};
  return {shape,
          roundToStorage(randomValues(shape.elements(), 1), precision),
          roundToStorage(randomValues(hidden * 9, 2), precision),
          roundToStorage(randomValues(hidden, 3), precision),
          roundToStorage(randomValues(hidden * c.cout, 4), precision),
          roundToStorage(randomValues(c.cout, 5), precision)};
}

ops::DepthwiseProject makeOp(runtime::Runtime& rt, const DepthwiseProjectCase& c, const Inputs& x,
                             const KernelConfig& config) {
  return ops::DepthwiseProject(rt, {c.hidden, c.cout, c.stride, c.dw_act, c.act}, x.depthwise,
                               x.depthwise_bias, x.project, x.project_bias, config, c.tile);
}

class DepthwiseProjectTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, DepthwiseProjectCase>> {};

TEST_P(DepthwiseProjectTest, MatchesNaiveReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Inputs x = makeInputs(c, config.precision);
  const ops::DepthwiseProject op = makeOp(rt, c, x, config);
  const Shape own = op.outputShape(x.shape);
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, x.shape, config, x.in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(op.enqueue(din, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  op.enqueue(din, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  // The depthwise output as the unfused network stores it: in the storage precision.
  const auto depthwise = roundToStorage(
      ref::depthwiseConv3x3(x.in, x.shape, x.depthwise, x.depthwise_bias, c.stride, c.dw_act),
      config.precision);
  const auto expected =
      check.expected(ref::pointwiseConv(depthwise, {c.hidden, own.h, own.w}, x.project,
                                        x.project_bias, c.cout, c.act, check.residualValues()));
  // fp32: a depthwise value is 9 products in [-1, 1] plus a bias (|d| <= 10, error
  // ~9·10·2^-24), the projection sums `hidden` of them weighted by |w| <= 1, so
  // 6e-6·(hidden + 9) is a wide margin over (hidden·10 + 90)·2^-24 while a dropped tap or
  // channel errs by ~0.1. With fp16 storage the kernel rounds its depthwise values to half as
  // the reference does, but from its own fp32 sum: where the two fall on either side of a
  // rounding boundary they differ by one half ulp (2^-10 relative), which the projection
  // carries into the output weighted by |w| <= 1: at most hidden·max|d|·2^-10 more. That
  // bound is loose; the bit-for-bit test below holds fp16 storage exactly.
  double abs = 6e-6 * (c.hidden + 9);
  if (config.precision != Precision::kF32) {
    double max_d = 0;
    for (float d : depthwise) max_d = std::max(max_d, static_cast<double>(std::fabs(d)));
    abs += c.hidden * max_d / 1024.0;
  }
  EXPECT_TRUE(allClose(got, expected, check.outputShape(), storageTolerance(config, {abs, 1e-5})));
}

// The fusion must not change the network's numbers: with buffer storage (stores round to
// nearest, as ROUND_TO_STORAGE) the fused op equals the depthwise and projection ops run
// one after the other, bit for bit. (rusticl's write_imagef to half images rounds toward
// zero, so image storage is left to the reference test above.)
TEST_P(DepthwiseProjectTest, EqualsTheTwoUnfusedOpsBitForBit) {
  const auto& [config, c] = GetParam();
  if (config.storage == Storage::kImage) GTEST_SKIP() << "image stores may round otherwise";
  auto& rt = testRuntime();
  const Inputs x = makeInputs(c, config.precision);
  const ops::DepthwiseProject fused = makeOp(rt, c, x, config);
  ops::DepthwiseConv3x3 depthwise(rt, {c.hidden, c.stride, c.dw_act}, x.depthwise, x.depthwise_bias,
                                  config);
  ops::PointwiseConv project(rt, {c.hidden, c.cout, c.act}, x.project, x.project_bias, config);
  const Shape own = fused.outputShape(x.shape);
  DeviceTensor din = makeTensor(rt, x.shape, config, x.in);
  std::vector<float> residual_values;
  DeviceTensor residual;
  ops::Epilogue epi;
  if (c.residual) {
    residual_values = roundToStorage(randomValues(own.elements(), 6), config.precision);
    residual = makeTensor(rt, own, config, residual_values);
    epi.residual = &residual;
  }
  DeviceTensor between(rt, {c.hidden, own.h, own.w}, config);
  DeviceTensor unfused(rt, own, config);
  DeviceTensor out(rt, own, config);
  depthwise.enqueue(din, between);
  project.enqueue(between, unfused, epi);
  fused.enqueue(din, out, epi);
  EXPECT_TRUE(bitIdentical(download(rt, out), download(rt, unfused)));
}

std::string caseName(const ::testing::TestParamInfo<DepthwiseProjectTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, DepthwiseProjectTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(DepthwiseProjectErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  const std::vector<float> wd(16 * 9, 0.1f), wp(4 * 16, 0.1f);
  const ops::DepthwiseProjectDesc desc{16, 4, 1, Activation::kRelu6, Activation::kNone};
  ops::DepthwiseProjectDesc no_cout = desc;
  no_cout.cout = 0;
  ops::DepthwiseProjectDesc stride3 = desc;
  stride3.stride = 3;
  EXPECT_THROW(ops::DepthwiseProject(rt, no_cout, wd, {}, {}, {}, config), InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, stride3, wd, {}, wp, {}, config), InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, desc, std::vector<float>(16 * 8), {}, wp, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, desc, wd, std::vector<float>(15), wp, {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, desc, wd, {}, std::vector<float>(5 * 16), {}, config),
               InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, desc, wd, {}, wp, std::vector<float>(3), config),
               InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, desc, wd, {}, wp, {}, config, {17, 1}), InvalidArgument);
  EXPECT_THROW(ops::DepthwiseProject(rt, desc, wd, {}, wp, {}, config, {2, 9}), InvalidArgument);

  ops::DepthwiseProject op(rt, desc, wd, {}, wp, {}, config);
  DeviceTensor in(rt, {16, 6, 7}, config);
  DeviceTensor wrong_c(rt, {15, 6, 7}, config);
  DeviceTensor out(rt, {4, 6, 7}, config);
  DeviceTensor wrong_size(rt, {4, 3, 4}, config);  // a stride-2 output
  DeviceTensor unallocated;
  EXPECT_THROW(op.enqueue(wrong_c, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, wrong_size), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 4 > 4 channels
  EXPECT_THROW(op.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, unallocated), InvalidArgument);
  EXPECT_THROW(op.enqueue(in, out, {&out, 0}), InvalidArgument);  // residual aliases output
}

// The network's rule (ops::depthwiseProjectPays): CPU-class tiles, one group of output blocks,
// a local tile within the device's local memory; GPU-class tiles keep the two launches.
TEST(DepthwiseProjectErrors, PaysOnlyWhereMeasuredAndWhereItFits) {
  auto& rt = testRuntime();
  KernelConfig cpu;
  cpu.cb = 16;
  cpu.tiles = TileClass::kCpu;
  const KernelConfig resolved = rt.resolve(cpu);
  const ops::DepthwiseProjectTile tile = ops::defaultDepthwiseProjectTile(resolved);
  const int one_group = tile.out_blocks * resolved.cb;
  EXPECT_TRUE(ops::depthwiseProjectPays(rt, resolved, 128, one_group));
  EXPECT_FALSE(ops::depthwiseProjectPays(rt, resolved, 128, one_group + 1));
  const auto per_channel =
      ops::depthwiseProjectLocalBytes(resolved, tile, resolved.cb) / resolved.cb;
  const int too_many = static_cast<int>(rt.device().local_mem_bytes / per_channel) + resolved.cb;
  EXPECT_FALSE(ops::depthwiseProjectPays(rt, resolved, too_many, one_group));
  const std::vector<float> wd(static_cast<std::size_t>(too_many) * 9, 0.1f),
      wp(static_cast<std::size_t>(too_many) * 4, 0.1f);
  EXPECT_THROW(ops::DepthwiseProject(rt, {too_many, 4, 1, Activation::kRelu6, Activation::kNone},
                                     wd, {}, wp, {}, resolved),
               InvalidArgument);
  KernelConfig gpu = cpu;
  gpu.cb = 4;
  gpu.tiles = TileClass::kGpu;
  EXPECT_FALSE(ops::depthwiseProjectPays(rt, rt.resolve(gpu), 16, 4));
}

}  // namespace
}  // namespace banet::test
