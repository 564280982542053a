// Tests of ops::CropOutput (cl_kernels/crop_output.cl) against
// tests/reference/ref_image_input.cpp, and the ImageInput -> CropOutput round trip.
#include "host/ops/crop_output.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "host/runtime/cl_error.h"
#include "tests/reference/ref_image_input.h"
#include "tests/support/test_support.h"

namespace banet::ops {
// gtest prints the round trip's parameter with this instead of raw bytes.
inline void PrintTo(PixelFormat format, std::ostream* os) {
  *os << pixelFormatName(format);
}
}  // namespace banet::ops

namespace banet::test {
namespace {

using ops::PixelFormat;

constexpr unsigned char kSentinel = 0xab;

// Reads the op's last crop through a stride of row + extra bytes, checks the bytes between
// rows kept the sentinel, and returns the dense rows.
std::vector<float> readStrided(const ops::CropOutput& crop, int extra_stride,
                               ::testing::AssertionResult& gaps) {
  const std::size_t row = static_cast<std::size_t>(crop.width()) * sizeof(float);
  const std::size_t stride = row + extra_stride;
  std::vector<unsigned char> host(stride * crop.height(), kSentinel);
  // float rows: the tests keep extra_stride a multiple of 4 for the cast.
  crop.read(reinterpret_cast<float*>(host.data()), static_cast<std::ptrdiff_t>(stride));
  std::vector<float> dense(static_cast<std::size_t>(crop.width()) * crop.height());
  gaps = ::testing::AssertionSuccess();
  for (int y = 0; y < crop.height(); ++y) {
    std::memcpy(dense.data() + static_cast<std::size_t>(y) * crop.width(), host.data() + y * stride,
                row);
    for (std::size_t i = row; i < stride; ++i)
      if (host[y * stride + i] != kSentinel) gaps = ::testing::AssertionFailure() << "row " << y;
  }
  return dense;
}

struct CropCase {
  const char* name;
  int w, h;     // the original image size
  int c;        // channels of the padded tensor
  int channel;  // the one cropped
  int extra_stride;
  bool narrow = false;  // the network's disparity: blocks of 4 lanes whatever the cb
};

// Odd sizes and an exact multiple, the 1-channel disparity, a channel in a second block
// (for cb 4) and a lane past the first, strides tight and wider than the row.
const CropCase kCases[] = {
    {"1ch_70x100", 70, 100, 1, 0, 0},
    {"1ch_33x47_wide_stride", 33, 47, 1, 0, 12},
    {"1ch_64x96_exact", 64, 96, 1, 0, 0},
    {"5ch_channel4_33x47", 33, 47, 5, 4, 4},
    {"10ch_channel9_5x3_wide_stride", 5, 3, 10, 9, 8},
    {"1ch_70x100_narrow", 70, 100, 1, 0, 0, true},
};

void PrintTo(const CropCase& c, std::ostream* os) {
  *os << c.name;
}

class CropOutputTest : public ::testing::TestWithParam<std::tuple<KernelConfig, CropCase>> {};

TEST_P(CropOutputTest, RecoversTheOriginalRegion) {
  const auto& [op_config, c] = GetParam();
  const KernelConfig config = c.narrow ? narrowLayout(op_config) : op_config;
  auto& rt = testRuntime();
  const ops::ImagePadding pad = ops::imagePadding(c.w, c.h);
  const Shape shape{c.c, pad.paddedHeight(c.h), pad.paddedWidth(c.w)};
  const auto padded =
      roundToStorage(randomValues(shape.elements(), 51, -300, 300), config.precision);
  DeviceTensor in = makeTensor(rt, shape, config, padded);
  ops::CropOutput crop(rt, config);
  crop.enqueue(in, c.w, c.h, c.channel);
  ::testing::AssertionResult gaps = ::testing::AssertionSuccess();
  const auto got = readStrided(crop, c.extra_stride, gaps);
  EXPECT_TRUE(gaps) << "bytes between rows were written";
  // A copy of stored values: exact.
  EXPECT_TRUE(allClose(got, ref::cropPlane(padded, shape, c.channel, pad.left, pad.top, c.w, c.h),
                       {1, c.h, c.w}, {0.0, 0.0}));
}

std::string caseName(const ::testing::TestParamInfo<CropOutputTest::ParamType>& info) {
  return std::string(std::get<1>(info.param).name) + "_" + std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(Ops, CropOutputTest,
                         ::testing::Combine(::testing::ValuesIn(allConfigs()),
                                            ::testing::ValuesIn(kCases)),
                         caseName);

// A smaller crop into the reused plane must leave the bigger crop's tail alone: a kernel
// writing past a row's end would write past the plane's end on the last row.
TEST(CropOutputPlane, SmallerCropWritesNothingPastItsPixels) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  ops::CropOutput crop(rt, config);
  const Shape big{1, 128, 96}, small{1, 64, 64};  // padded 70x100 and 33x47
  DeviceTensor a = makeTensor(rt, big, config, randomValues(big.elements(), 71));
  DeviceTensor b = makeTensor(rt, small, config, randomValues(small.elements(), 72));
  crop.enqueue(a, 70, 100);
  std::vector<float> before(70 * 100), after(70 * 100);
  rt.read(crop.plane(), before.data(), before.size() * sizeof(float));
  crop.enqueue(b, 33, 47);
  ASSERT_EQ(crop.plane().bytes(), after.size() * sizeof(float));  // reused, not regrown
  rt.read(crop.plane(), after.data(), after.size() * sizeof(float));
  for (std::size_t i = 33 * 47; i < after.size(); ++i)
    ASSERT_EQ(after[i], before[i]) << "plane element " << i << " past the 33x47 crop";
}

// Image -> padded tensor -> crop of each channel gives back the image's own R, G, B.
class CropOutputRoundTrip : public ::testing::TestWithParam<std::tuple<KernelConfig, PixelFormat>> {
};

TEST_P(CropOutputRoundTrip, RecoversEveryChannelOfTheImage) {
  const auto& [config, format] = GetParam();
  auto& rt = testRuntime();
  const int w = 33, h = 47, bpp = ops::bytesPerPixel(format);
  const std::ptrdiff_t stride = w * bpp + 5;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(stride) * h);
  std::mt19937 gen(60);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(gen() & 0xff);
  const ops::HostImage image{w, h, stride, format, bytes.data()};

  ops::ImageInput input(rt, config);
  DeviceTensor padded(rt, input.outputShape(w, h), config);
  std::vector<unsigned char> pixels;  // read by the upload until the first crop.read waits
  input.enqueue(image, pixels, padded);
  const auto planes = ref::imagePlanes(image);
  ops::CropOutput crop(rt, config);
  for (int channel = 0; channel < 3; ++channel) {
    crop.enqueue(padded, w, h, channel);
    std::vector<float> got(static_cast<std::size_t>(w) * h);
    crop.read(got.data(), w * static_cast<std::ptrdiff_t>(sizeof(float)));
    const std::vector<float> want(planes.begin() + channel * w * h,
                                  planes.begin() + (channel + 1) * w * h);
    EXPECT_TRUE(allClose(got, want, {1, h, w}, {0.0, 0.0})) << "channel " << channel;  // copies
  }
}

std::string roundTripName(const ::testing::TestParamInfo<CropOutputRoundTrip::ParamType>& info) {
  return std::string(ops::pixelFormatName(std::get<1>(info.param))) + "_" +
         std::get<0>(info.param).name();
}

INSTANTIATE_TEST_SUITE_P(
    Ops, CropOutputRoundTrip,
    ::testing::Combine(::testing::ValuesIn(allConfigs()),
                       ::testing::Values(PixelFormat::kRGB8, PixelFormat::kBGR8,
                                         PixelFormat::kRGBA8, PixelFormat::kBGRA8,
                                         PixelFormat::kGray8)),
    roundTripName);

TEST(CropOutputErrors, RejectsBadTensorsSizesAndDestinations) {
  auto& rt = testRuntime();
  const KernelConfig config = rt.defaultConfig();
  ops::CropOutput crop(rt, config);
  std::vector<float> dst(33 * 47);
  const std::ptrdiff_t row = 33 * sizeof(float);
  EXPECT_THROW(crop.read(dst.data(), row), InvalidArgument);  // nothing cropped yet

  DeviceTensor in(rt, {1, 64, 64}, config);  // the padded size of 33x47
  DeviceTensor unpadded(rt, {1, 47, 33}, config);
  DeviceTensor unallocated;
  EXPECT_THROW(crop.enqueue(unpadded, 33, 47), InvalidArgument);
  EXPECT_THROW(crop.enqueue(in, 33, 65), InvalidArgument);  // pads to 96 rows
  EXPECT_THROW(crop.enqueue(in, 0, 47), InvalidArgument);
  EXPECT_THROW(crop.enqueue(in, 33, -47), InvalidArgument);
  EXPECT_THROW(crop.enqueue(in, 33, 47, 1), InvalidArgument);  // one channel only
  EXPECT_THROW(crop.enqueue(in, 33, 47, -1), InvalidArgument);
  EXPECT_THROW(crop.enqueue(unallocated, 33, 47), InvalidArgument);
  const KernelConfig other = otherLayout(config);
  DeviceTensor other_layout(rt, {1, 64, 64}, other);
  EXPECT_THROW(crop.enqueue(other_layout, 33, 47), InvalidArgument);

  crop.enqueue(in, 33, 47);  // valid
  EXPECT_THROW(crop.read(nullptr, row), InvalidArgument);
  EXPECT_THROW(crop.read(dst.data(), row - 4), InvalidArgument);
  EXPECT_THROW(crop.read(dst.data(), -row), InvalidArgument);
  crop.read(dst.data(), row);  // and the valid read still works
  EXPECT_EQ(dst[0], 0.0f);     // the tensor is zero-filled
}

}  // namespace
}  // namespace banet::test
