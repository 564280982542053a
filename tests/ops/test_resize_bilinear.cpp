// Tests of ops::ResizeBilinear (cl_kernels/resize_bilinear.cl) against the tent-filter
// reference in tests/reference/ref_resize_bilinear.cpp and against values PyTorch prints.
#include "host/ops/resize_bilinear.h"

#include <gtest/gtest.h>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_resize_bilinear.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

struct ResizeCase {
  const char* name;
  int c, h, w, out_h, out_w;
  bool residual;
  int channel_offset;          // where the op writes in a wider output
  int out_channels;            // channels of that output (>= offset + c)
  bool narrow_output = false;  // blocks of 4 lanes whatever the cb (the optional maps)
};

// ×2 and ×4 (the attention's F8, F16 → 1/4), non-integer factors, downscaling, mixed axes,
// identity, a 1×1 input, channel counts off the block, odd output widths off the tile (TW 4),
// and the attention's cat(conv0, up(conv1), up(conv2)) at an unaligned offset.
const ResizeCase kCases[] = {
    {"up2", 5, 3, 5, 6, 10, false, 0, 5},
    {"up4", 16, 3, 4, 12, 16, false, 0, 16},
    {"up_fractional", 3, 5, 7, 9, 11, false, 0, 3},
    {"down", 9, 11, 13, 4, 5, false, 0, 9},
    {"down_y_up_x", 1, 6, 3, 3, 8, false, 0, 1},
    {"identity", 4, 4, 5, 4, 5, false, 0, 4},
    {"one_pixel", 2, 1, 1, 3, 2, false, 0, 2},
    {"up4_concat_offset", 6, 3, 3, 12, 12, false, 5, 20},
    {"up2_residual", 8, 4, 4, 8, 8, true, 0, 8},
    {"up4_one_channel_narrow", 1, 3, 5, 12, 20, false, 0, 1, true},
    {"up2_three_channels_narrow", 3, 4, 3, 8, 6, false, 0, 3, true},
};

void PrintTo(const ResizeCase& c, std::ostream* os) {
  *os << c.name;
}

class ResizeBilinearTest : public ::testing::TestWithParam<std::tuple<KernelConfig, ResizeCase>> {};

TEST_P(ResizeBilinearTest, MatchesTentReference) {
  const auto& [config, c] = GetParam();
  auto& rt = testRuntime();
  const Shape in_shape{c.c, c.h, c.w};
  const auto in = roundToStorage(randomValues(in_shape.elements(), 21), config.precision);
  ops::ResizeBilinear resize(rt, {c.out_h, c.out_w, c.narrow_output}, config);
  const Shape own = resize.outputShape(in_shape);
  // See below for the bound.
  const Tolerance tolerance = storageTolerance(config, {2e-5, 1e-5});
  if (c.narrow_output) {  // written whole into a tensor of its own, 4 lanes a pixel
    DeviceTensor din = makeTensor(rt, in_shape, config, in);
    DeviceTensor out(rt, own, narrowLayout(config));
    fillRawBytes(rt, out);  // garbage, so a pixel or lane the kernel skips would show
    resize.enqueue(din, out);
    const auto expected = ref::resizeBilinear(in, in_shape, c.out_h, c.out_w, {});
    EXPECT_TRUE(allClose(download(rt, out), expected, own, tolerance));
    return;
  }
  EpilogueCheck check(rt, config, own, c.residual, c.channel_offset, c.out_channels);
  DeviceTensor din = makeTensor(rt, in_shape, config, in);
  if (check.imageRefuses()) {  // whole texels only: the op must refuse, not corrupt
    EXPECT_THROW(resize.enqueue(din, check.output(), check.epilogue()), InvalidArgument);
    return;
  }
  resize.enqueue(din, check.output(), check.epilogue());
  const auto got = download(rt, check.output());
  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, check.output()), check.output()));

  const auto ref = ref::resizeBilinear(in, in_shape, c.out_h, c.out_w, check.residualValues());
  const auto expected = check.expected(ref);
  // A convex blend of 4 values in [-1, 1]: fp32 arithmetic errs by a few 2^-24. The kernel's
  // float scale and src (|src| < 16 here) are off by ~ulp(16) = 2^-19 ≈ 2e-6, which moves λ
  // by that much and the result by at most twice it; 2e-5 covers both with margin while a
  // wrong neighbour or λ errs by ~0.1.
  EXPECT_TRUE(allClose(got, expected, check.outputShape(), tolerance));
}

std::string caseName(const ::testing::TestParamInfo<ResizeBilinearTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ResizeBilinearTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

// Values printed by PyTorch's F.interpolate(mode='bilinear', align_corners=False).
class ResizeBilinearPyTorch : public ::testing::TestWithParam<KernelConfig> {};

std::vector<float> resizeOnDevice(const KernelConfig& config, const std::vector<float>& in,
                                  const Shape& in_shape, int out_h, int out_w) {
  auto& rt = testRuntime();
  ops::ResizeBilinear resize(rt, {out_h, out_w}, config);
  DeviceTensor din = makeTensor(rt, in_shape, config, in);
  DeviceTensor dout(rt, resize.outputShape(in_shape), config);
  resize.enqueue(din, dout);
  return download(rt, dout);
}

// Every value here and every λ involved is a multiple of 1/4, exact in fp32 and fp16, so
// the kernel must reproduce them to rounding of the final blend only.
constexpr Tolerance kExact{1e-6, 0};

TEST_P(ResizeBilinearPyTorch, Upsamples2x2To4x4) {
  // F.interpolate(torch.tensor([[[[1., 2.], [3., 4.]]]]), size=(4, 4), mode='bilinear')
  const std::vector<float> expected = {1.0f, 1.25f, 1.75f, 2.0f,  //
                                       1.5f, 1.75f, 2.25f, 2.5f,  //
                                       2.5f, 2.75f, 3.25f, 3.5f,  //
                                       3.0f, 3.25f, 3.75f, 4.0f};
  const auto got = resizeOnDevice(GetParam(), {1, 2, 3, 4}, {1, 2, 2}, 4, 4);
  EXPECT_TRUE(allClose(got, expected, {1, 4, 4}, kExact));
}

TEST_P(ResizeBilinearPyTorch, Downsamples4x4To2x2) {
  // F.interpolate(torch.arange(16.).view(1, 1, 4, 4), size=(2, 2), mode='bilinear'): each
  // output is the mean of a 2×2 quad (src = 0.5 and 2.5), no antialiasing.
  std::vector<float> in(16);
  for (int i = 0; i < 16; ++i) in[i] = static_cast<float>(i);
  const auto got = resizeOnDevice(GetParam(), in, {1, 4, 4}, 2, 2);
  EXPECT_TRUE(allClose(got, {2.5f, 4.5f, 10.5f, 12.5f}, {1, 2, 2}, kExact));
}

INSTANTIATE_TEST_SUITE_P(Ops, ResizeBilinearPyTorch, ::testing::ValuesIn(allConfigs()), configName);

TEST(ResizeBilinearErrors, RejectsBadDescriptionsAndArguments) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  EXPECT_THROW(ops::ResizeBilinear(rt, {0, 4}, config), InvalidArgument);
  EXPECT_THROW(ops::ResizeBilinear(rt, {4, -1}, config), InvalidArgument);

  ops::ResizeBilinear resize(rt, {6, 10}, config);
  DeviceTensor in(rt, {5, 3, 5}, config);
  DeviceTensor out(rt, {5, 6, 10}, config);
  DeviceTensor wrong_size(rt, {5, 6, 9}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(resize.enqueue(in, wrong_size), InvalidArgument);
  EXPECT_THROW(resize.enqueue(in, out, {nullptr, 1}), InvalidArgument);  // 1 + 5 > 5 channels
  EXPECT_THROW(resize.enqueue(unallocated, out), InvalidArgument);
  EXPECT_THROW(resize.enqueue(in, unallocated), InvalidArgument);
  DeviceTensor bad_res(rt, {4, 6, 10}, config);
  EXPECT_THROW(resize.enqueue(in, out, {&bad_res, 0}), InvalidArgument);
  ops::ResizeBilinear same_size(rt, {3, 5}, config);
  EXPECT_THROW(same_size.enqueue(in, in), InvalidArgument);  // in-place would read its output
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {5, 3, 5}, other);
  EXPECT_THROW(resize.enqueue(other_layout, out), InvalidArgument);
  DeviceTensor other_out(rt, {5, 6, 10}, other);
  EXPECT_THROW(resize.enqueue(in, other_out), InvalidArgument);
  resize.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

// A narrow output (cb above 4) is written whole: at most 4 channels, no residual, no
// offset, and in the narrow layout.
TEST(ResizeBilinearErrors, NarrowOutputIsWrittenWhole) {
  auto& rt = testRuntime();
  KernelConfig config = rt.defaultConfig();
  config.storage = Storage::kBuffer;
  config.cb = 16;
  const KernelConfig narrow = narrowLayout(config);
  ops::ResizeBilinear resize(rt, {8, 8, true}, config);
  DeviceTensor in(rt, {1, 4, 4}, config);
  DeviceTensor five(rt, {5, 4, 4}, config);
  DeviceTensor out(rt, {1, 8, 8}, narrow);
  DeviceTensor out_five(rt, {5, 8, 8}, narrow);
  DeviceTensor wide(rt, {1, 8, 8}, config);
  DeviceTensor residual(rt, {1, 8, 8}, config);
  EXPECT_THROW(resize.enqueue(in, wide), InvalidArgument);
  EXPECT_THROW(resize.enqueue(five, out_five), InvalidArgument);
  EXPECT_THROW(resize.enqueue(in, out, {&residual, 0}), InvalidArgument);
  resize.enqueue(in, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
