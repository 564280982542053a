// Tests of ops::ImageInput and ops::imagePadding (cl_kernels/image_input.cl) against
// tests/reference/ref_image_input.cpp.
#include "host/ops/image_input.h"

#include <gtest/gtest.h>

#include <random>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_image_input.h"
#include "tests/support/padding_lanes.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

using ops::PixelFormat;

// A random image whose buffer ends right after the last row's pixels, so reading a whole
// stride for the last row would run past it.
struct TestImage {
  std::vector<std::uint8_t> bytes;
  ops::HostImage image;
};

TestImage makeImage(int w, int h, PixelFormat format, int extra_stride, std::uint32_t seed) {
  TestImage t;
  const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(w) * ops::bytesPerPixel(format);
  const std::ptrdiff_t stride = row + extra_stride;
  t.bytes.resize(static_cast<std::size_t>(stride * (h - 1) + row));
  std::mt19937 gen(seed);
  for (auto& b : t.bytes) b = static_cast<std::uint8_t>(gen() & 0xff);
  t.image = {w, h, stride, format, t.bytes.data()};
  return t;
}

// The authors' padding written out again: up to the next multiple of 32, centred with
// the odd pixel on the right / bottom.
void authorsPadding(int size, int& before, int& after) {
  const int total = (size + 31) / 32 * 32 - size;
  before = total / 2;
  after = total - before;
}

std::vector<float> expectedTensor(const ops::HostImage& image) {
  int left, right, top, bottom;
  authorsPadding(image.width, left, right);
  authorsPadding(image.height, top, bottom);
  return ref::padReplicate(ref::imagePlanes(image), {3, image.height, image.width}, left, right,
                           top, bottom);
}

TEST(ImagePadding, CentresLikeTheAuthors) {
  const struct {
    int size, before, after;
  } cases[] = {{70, 13, 13}, {100, 14, 14}, {33, 15, 16}, {47, 8, 9},
               {64, 0, 0},   {96, 0, 0},    {1, 15, 16},  {544, 0, 0}};
  for (const auto& c : cases) {
    const ops::ImagePadding p = ops::imagePadding(c.size, c.size);
    EXPECT_EQ(p.left, c.before) << c.size;
    EXPECT_EQ(p.right, c.after) << c.size;
    EXPECT_EQ(p.top, c.before) << c.size;
    EXPECT_EQ(p.bottom, c.after) << c.size;
    EXPECT_EQ(p.paddedWidth(c.size) % 32, 0) << c.size;
  }
  const ops::ImagePadding p = ops::imagePadding(70, 47);  // width and height independent
  EXPECT_EQ(p.left, 13);
  EXPECT_EQ(p.top, 8);
  EXPECT_EQ(p.bottom, 9);
  EXPECT_THROW(ops::imagePadding(0, 5), InvalidArgument);
  EXPECT_THROW(ops::imagePadding(5, -1), InvalidArgument);
}

struct ImageCase {
  const char* name;
  int w, h;
  PixelFormat format;
  int extra_stride;     // bytes past each row
  bool narrow = false;  // the network's images: blocks of 4 lanes whatever the cb
};

// Odd sizes (70x100, 33x47), an exact multiple (64x96), an image smaller than its border
// (5x3: every padded pixel but 15 replicates), each format, tight and wider strides.
const ImageCase kCases[] = {
    {"rgb8_70x100", 70, 100, PixelFormat::kRGB8, 0},
    {"bgr8_33x47", 33, 47, PixelFormat::kBGR8, 0},
    {"rgba8_64x96_exact", 64, 96, PixelFormat::kRGBA8, 0},
    {"bgra8_33x47_wide_stride", 33, 47, PixelFormat::kBGRA8, 13},
    {"gray8_70x100_wide_stride", 70, 100, PixelFormat::kGray8, 6},
    {"rgb8_5x3_wide_stride", 5, 3, PixelFormat::kRGB8, 1},
    {"rgb8_70x100_narrow", 70, 100, PixelFormat::kRGB8, 0, true},
};

void PrintTo(const ImageCase& c, std::ostream* os) {
  *os << c.name;
}

class ImageInputTest : public ::testing::TestWithParam<std::tuple<KernelConfig, ImageCase>> {};

TEST_P(ImageInputTest, MatchesNaiveReference) {
  const auto& [op_config, c] = GetParam();
  const KernelConfig config = c.narrow ? narrowLayout(op_config) : op_config;
  auto& rt = testRuntime();
  const TestImage img = makeImage(c.w, c.h, c.format, c.extra_stride, 21);
  ops::ImageInput op(rt, config);
  std::vector<unsigned char> pixels;  // read by the upload until the download waits
  const Shape shape = op.outputShape(c.w, c.h);
  DeviceTensor out(rt, shape, config);
  fillRawBytes(rt, out);  // garbage everywhere, padding lanes included
  op.enqueue(img.image, pixels, out);

  EXPECT_TRUE(paddingLanesZero(downloadRaw(rt, out), out));
  // Integers 0..255 are exact in fp32 and fp16, and the kernel only copies them.
  EXPECT_TRUE(allClose(download(rt, out), expectedTensor(img.image), shape, {0.0, 0.0}));
}

std::string caseName(const ::testing::TestParamInfo<ImageInputTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, ImageInputTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

TEST(ImageInputStaging, ReusesAndRegrowsItsUploadBuffer) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  ops::ImageInput op(rt, config);
  // Medium, then larger (regrow), then smaller (reuse with stale bytes beyond its rows).
  const ImageCase sequence[] = {{"a", 33, 47, PixelFormat::kRGB8, 0},
                                {"b", 70, 100, PixelFormat::kRGBA8, 0},
                                {"c", 5, 3, PixelFormat::kGray8, 2}};
  std::uint32_t seed = 30;
  std::vector<unsigned char> pixels;
  for (const ImageCase& c : sequence) {
    const TestImage img = makeImage(c.w, c.h, c.format, c.extra_stride, ++seed);
    const Shape shape = op.outputShape(c.w, c.h);
    DeviceTensor out(rt, shape, config);
    op.enqueue(img.image, pixels, out);
    EXPECT_TRUE(allClose(download(rt, out), expectedTensor(img.image), shape, {0.0, 0.0}))
        << c.w << "x" << c.h;
  }
}

TEST(ImageInputErrors, RejectsBadImagesAndOutputs) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  ops::ImageInput op(rt, config);
  const TestImage img = makeImage(33, 47, PixelFormat::kRGB8, 0, 40);
  DeviceTensor out(rt, op.outputShape(33, 47), config);
  std::vector<unsigned char> pixels;
  auto bad = [&](auto change) {
    ops::HostImage image = img.image;
    change(image);
    return image;
  };
  EXPECT_THROW(op.enqueue(bad([](auto& i) { i.data = nullptr; }), pixels, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(bad([](auto& i) { i.width = 0; }), pixels, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(bad([](auto& i) { i.height = -47; }), pixels, out), InvalidArgument);
  EXPECT_THROW(op.enqueue(bad([](auto& i) { i.stride = 33 * 3 - 1; }), pixels, out),
               InvalidArgument);
  EXPECT_THROW(op.enqueue(bad([](auto& i) { i.stride = -99; }), pixels, out), InvalidArgument);
  // The same bytes read as RGBA need a 132-byte stride.
  EXPECT_THROW(op.enqueue(bad([](auto& i) { i.format = PixelFormat::kRGBA8; }), pixels, out),
               InvalidArgument);
  EXPECT_THROW(
      op.enqueue(bad([](auto& i) { i.format = static_cast<PixelFormat>(9); }), pixels, out),
      InvalidArgument);

  DeviceTensor wrong_c(rt, {4, 64, 64}, config);
  DeviceTensor unpadded(rt, {3, 47, 33}, config);
  DeviceTensor narrow(rt, {3, 64, 32}, config);  // the output is 3x64x64
  DeviceTensor unallocated;
  EXPECT_THROW(op.enqueue(img.image, pixels, wrong_c), InvalidArgument);
  EXPECT_THROW(op.enqueue(img.image, pixels, unpadded), InvalidArgument);
  EXPECT_THROW(op.enqueue(img.image, pixels, narrow), InvalidArgument);
  EXPECT_THROW(op.enqueue(img.image, pixels, unallocated), InvalidArgument);
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, op.outputShape(33, 47), other);
  EXPECT_THROW(op.enqueue(img.image, pixels, other_layout), InvalidArgument);
  EXPECT_THROW(ops::bytesPerPixel(static_cast<PixelFormat>(-1)), InvalidArgument);
  op.enqueue(img.image, pixels, out);  // and the valid call still works
  rt.finish();
}

}  // namespace
}  // namespace banet::test
