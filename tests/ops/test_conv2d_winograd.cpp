// Tests of ops::Conv2dWinograd (cl_kernels/conv2d_winograd.cl) against the naive direct
// convolution of tests/reference/ref_conv2d.cpp, and of where ops::Conv2d chooses it.
#include "host/ops/conv2d_winograd.h"

#include <gtest/gtest.h>

#include "host/ops/conv2d.h"
#include "host/runtime/cl_error.h"
#include "tests/reference/ref_conv2d.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::Activation;
using ops::WinogradTile;

struct WinogradCase {
  const char* name;
  int cin, cout, h, w;
  bool bias;
  Activation act;
  bool residual;
  int channel_offset;  // where the op writes in a wider output
  int out_channels;    // channels of that output (>= offset + cout)
};

// Odd sizes (a last tile half outside the output in x, y or both), 1×1 and one-column inputs
// (every tap but the centre in the padding), channel counts off the block (a partial last
// output group with 2 blocks a work-item), every epilogue and a concatenation offset.
const WinogradCase kCases[] = {
    {"odd_partial_blocks", 5, 20, 9, 13, true, Activation::kRelu6, false, 0, 20},
    {"one_pixel", 16, 16, 1, 1, false, Activation::kNone, false, 0, 16},
    {"thin_residual", 17, 33, 2, 7, true, Activation::kLeakyRelu, true, 0, 33},
    {"offset_concat", 24, 24, 8, 7, true, Activation::kRelu, false, 24, 48},
    {"column_odd_offset", 12, 8, 11, 1, true, Activation::kSigmoid, false, 3, 13},
};

void PrintTo(const WinogradCase& c, std::ostream* os) {
  *os << c.name;
}

// Runs one case through a Winograd conv of `tile` (the op's own choice when empty) and
// compares with the direct reference.
void expectMatchesDirect(const KernelConfig& config, const WinogradCase& c,
                         std::optional<WinogradTile> tile) {
  auto& rt = testRuntime();
  const Shape in_shape{c.cin, c.h, c.w};
  const auto in = randomValues(in_shape.elements(), 1);
  const auto weight = randomValues(static_cast<std::size_t>(c.cout) * c.cin * 9, 2);
  const auto bias = c.bias ? randomValues(c.cout, 3) : std::vector<float>{};
  ops::Conv2dWinograd conv(rt, c.cin, c.cout, c.act, weight, bias, config, tile);
  const int size = conv.tile().size;
  const Shape own{c.cout, c.h, c.w};
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape, config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(conv.enqueue(din, check.output(), check.epilogue(), "winograd"), InvalidArgument);
    return;
  }
  conv.enqueue(din, check.output(), check.epilogue(), "winograd");
  const auto got = download(rt, check.output());
  const auto expected = check.expected(
      ref::conv2d(in, in_shape, weight, bias, c.cout, 3, 1, c.act, check.residualValues()));
  // The direct kernel's bound (test_conv2d.cpp: 2e-6·n for n = 9·cin products of values in
  // [-1, 1]) times 4: the transforms add and subtract before multiplying, |Bᵀ d B| <= 4·max|d|
  // and |G g Gᵀ| <= 2.25·max|g|, so the rounded intermediates are up to 9 times larger, and
  // Aᵀ (.) A sums 9 of the 16 products of a tile. A wrong tap, sign or position errs by ~0.1.
  const double n = static_cast<double>(c.cin) * 9;
  // F(4×4) rounds larger intermediates still (|Bᵀ d B| <= 100·max|d|, Aᵀ's rows weigh up to
  // 19), but its products' G factors are small (|G g Gᵀ| <= max|g|): measured here at most
  // 4.7e-7·n, so the same bound holds with a margin of 17.
  EXPECT_TRUE(allClose(got, expected, check.outputShape(), {8e-6 * n, 1e-5}))
      << "F(" << size << "x" << size << ", 3x3)";
}

std::vector<KernelConfig> winogradConfigs() {
  std::vector<KernelConfig> configs;
  for (const KernelConfig& c : allConfigs())
    if (ops::winogradSupports(c)) configs.push_back(c);
  return configs;
}

class Conv2dWinogradTest : public ::testing::TestWithParam<std::tuple<KernelConfig, WinogradCase>> {
};

TEST_P(Conv2dWinogradTest, MatchesDirectReference) {
  const auto& [config, c] = GetParam();
  expectMatchesDirect(config, c, std::nullopt);
}

INSTANTIATE_TEST_SUITE_P(Ops, Conv2dWinogradTest,
                         ::testing::Combine(::testing::ValuesIn(winogradConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         [](const auto& info) {
                           return std::string(std::get<1>(info.param).name) + "_" +
                                  std::get<0>(info.param).name();
                         });

// Every work-item tile the kernel is built in, not only those winogradTile picks today:
// several blocks (with a partial last group), several tiles (sharing input columns), and
// 1, 2 or 4 positions a pass, on the CPU default block and a narrower one; F(4×4) with
// one position at a time, a whole row of six, and 3 blocks × 3 tiles × 4 (cb 16 runs its
// defaults, 2 × 2 × 1 and 1 × 3 × 2, in Conv2dWinogradTest).
const WinogradTile kTiles[] = {{1, 1, 4}, {2, 2, 1},    {1, 2, 2},    {2, 1, 2},   {3, 3, 1},
                               {1, 4, 4}, {2, 2, 1, 4}, {1, 1, 6, 4}, {3, 3, 4, 4}};

KernelConfig cpuConfig(int cb) {
  KernelConfig config;
  config.cb = cb, config.tiles = TileClass::kCpu;
  return config;
}

class Conv2dWinogradTileTest
    : public ::testing::TestWithParam<std::tuple<KernelConfig, WinogradTile, WinogradCase>> {};

TEST_P(Conv2dWinogradTileTest, MatchesDirectReference) {
  const auto& [config, tile, c] = GetParam();
  expectMatchesDirect(config, c, tile);
}

INSTANTIATE_TEST_SUITE_P(Ops, Conv2dWinogradTileTest,
                         ::testing::Combine(::testing::Values(cpuConfig(16), cpuConfig(8)),
                                            ::testing::ValuesIn(kTiles),
                                            ::testing::ValuesIn(kCases)),
                         [](const auto& info) {
                           const WinogradTile& t = std::get<1>(info.param);
                           return std::string(std::get<2>(info.param).name) + "_ob" +
                                  std::to_string(t.output_blocks) + "_tt" +
                                  std::to_string(t.tiles) + "_np" + std::to_string(t.positions) +
                                  (t.size == 2 ? "" : "_f" + std::to_string(t.size)) + "_" +
                                  std::get<0>(info.param).name();
                         });

// U = G g Gᵀ for a kernel that is 1 at one tap: the outer product of G's columns, placed at
// (group, position, input channel, block in group, lane), for F(2×2) and F(4×4).
TEST(Conv2dWinogradWeights, TransformAndPlacementOfOneTap) {
  const double g2[6][3] = {{1, 0, 0}, {0.5, 0.5, 0.5}, {0.5, -0.5, 0.5}, {0, 0, 1}};
  const double g4[6][3] = {{1.0 / 4, 0, 0},
                           {-1.0 / 6, -1.0 / 6, -1.0 / 6},
                           {-1.0 / 6, 1.0 / 6, -1.0 / 6},
                           {1.0 / 24, 1.0 / 12, 1.0 / 6},
                           {1.0 / 24, -1.0 / 12, 1.0 / 6},
                           {0, 0, 1}};
  const int cout = 20, cin = 3, cb = 8, ob = 2;  // 3 blocks: groups of 2, the last partial
  const int oc = 17, ic = 2, ky = 0, kx = 1;
  std::vector<float> w(static_cast<std::size_t>(cout) * cin * 9, 0.0f);
  w[(static_cast<std::size_t>(oc) * cin + ic) * 9 + ky * 3 + kx] = 1.0f;
  for (int size : {2, 4}) {
    const auto& g = size == 2 ? g2 : g4;
    const int side = size + 2, positions = side * side;
    const auto u = ops::packWinogradWeight(w, cout, cin, cb, ob, size);
    const int cin_pad = 8, groups = 2;
    ASSERT_EQ(u.size(), static_cast<std::size_t>(groups) * positions * cin_pad * ob * cb);
    std::size_t nonzero = 0;
    for (float v : u) nonzero += v != 0.0f;
    // G's column ky = 0 and column kx = 1 have 3 and 2 non-zeros (F(2×2)), 5 and 4 (F(4×4))
    EXPECT_EQ(nonzero, size == 2 ? 6u : 20u);
    for (int xi = 0; xi < side; ++xi)
      for (int nu = 0; nu < side; ++nu) {
        const int block = oc / cb;
        const std::size_t at =
            (((static_cast<std::size_t>(block / ob) * positions + xi * side + nu) * cin_pad + ic) *
                 ob +
             block % ob) *
                cb +
            oc % cb;
        EXPECT_FLOAT_EQ(u[at], static_cast<float>(g[xi][ky] * g[nu][kx]))
            << "F" << size << " " << xi << "," << nu;
      }
  }
  EXPECT_THROW(ops::packWinogradWeight(w, cout, cin, cb, ob, 3), InvalidArgument);
}

TEST(Conv2dWinogradChoice, DirectWinogradOrAutoByConfigAndShape) {
  KernelConfig cpu;
  cpu.cb = 16, cpu.tiles = TileClass::kCpu, cpu.muladd = MulAdd::kFma;
  const ops::Conv2dDesc wide{32, 32, 3, 1, Activation::kRelu6};
  EXPECT_TRUE(ops::useWinograd(wide, cpu));
  EXPECT_FALSE(ops::useWinograd({8, 32, 3, 1, Activation::kNone}, cpu));   // too few inputs
  EXPECT_FALSE(ops::useWinograd({32, 32, 3, 2, Activation::kNone}, cpu));  // stride 2
  EXPECT_FALSE(ops::useWinograd({32, 32, 5, 1, Activation::kNone}, cpu));  // 5×5
  EXPECT_FALSE(ops::useWinograd({3, 32, 3, 1, Activation::kNone, /*narrow_input=*/true}, cpu));
  KernelConfig gpu = cpu;
  gpu.tiles = TileClass::kGpu;
  EXPECT_FALSE(ops::useWinograd(wide, gpu));  // auto: not measured on a GPU yet
  gpu.conv3x3 = Conv3x3::kWinograd;
  EXPECT_TRUE(ops::useWinograd(wide, gpu));
  KernelConfig direct = cpu;
  direct.conv3x3 = Conv3x3::kDirect;
  EXPECT_FALSE(ops::useWinograd(wide, direct));
  KernelConfig half = cpu;
  half.precision = Precision::kF16Storage, half.conv3x3 = Conv3x3::kWinograd;
  EXPECT_FALSE(ops::useWinograd(wide, half));  // fp32 only, even when asked for
  EXPECT_EQ(parseConfigSpec("conv3x3=direct", cpu).conv3x3, Conv3x3::kDirect);
  EXPECT_EQ(parseConfigSpec("conv3x3=winograd", cpu).name(), "f32_cb16_fma_cpu_wino");
  EXPECT_THROW(parseConfigSpec("conv3x3=fft", cpu), InvalidArgument);
}

TEST(Conv2dWinogradErrors, RejectsBadConfigsTilesAndArguments) {
  auto& rt = testRuntime();
  const std::vector<float> w(8 * 4 * 9, 0.1f);
  KernelConfig half = rt.defaultConfig();
  half.precision = Precision::kF16Storage;
  EXPECT_THROW(ops::Conv2dWinograd(rt, 4, 8, Activation::kNone, w, {}, half), InvalidArgument);
  KernelConfig config = rt.defaultConfig();
  config.precision = Precision::kF32;
  config.storage = Storage::kBuffer;
  EXPECT_THROW(
      ops::Conv2dWinograd(rt, 4, 8, Activation::kNone, w, {}, config, WinogradTile{1, 1, 3}),
      InvalidArgument);
  EXPECT_THROW(  // 36 positions are not taken 5 at a time, nor is 3 an output tile side
      ops::Conv2dWinograd(rt, 4, 8, Activation::kNone, w, {}, config, WinogradTile{1, 1, 5, 4}),
      InvalidArgument);
  EXPECT_THROW(
      ops::Conv2dWinograd(rt, 4, 8, Activation::kNone, w, {}, config, WinogradTile{1, 1, 1, 3}),
      InvalidArgument);
  EXPECT_THROW(ops::Conv2dWinograd(rt, 4, 8, Activation::kNone, std::vector<float>(5), {}, config),
               InvalidArgument);
  ops::Conv2dWinograd conv(rt, 4, 8, Activation::kNone, w, {}, config);
  DeviceTensor in(rt, {4, 6, 6}, config);
  DeviceTensor wrong_c(rt, {5, 6, 6}, config);
  DeviceTensor out(rt, {8, 6, 6}, config);
  DeviceTensor small(rt, {8, 5, 6}, config);
  EXPECT_THROW(conv.enqueue(wrong_c, out, {}, "w"), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, small, {}, "w"), InvalidArgument);
  EXPECT_THROW(conv.enqueue(in, out, {nullptr, 1}, "w"), InvalidArgument);
  conv.enqueue(in, out, {}, "w");  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
