// Tests of the blocked layout, fp16 conversion and device round trips (host/tensor/).
#include "host/tensor/tensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "host/runtime/cl_error.h"
#include "host/tensor/half.h"
#include "tests/support/test_support.h"

namespace banet::test {
namespace {

TEST(BlockedLayout, PacksChannelsIntoBlocksWithZeroPadding) {
  const Shape s{5, 2, 3};
  std::vector<float> nchw(s.elements());
  for (std::size_t i = 0; i < nchw.size(); ++i) nchw[i] = static_cast<float>(i + 1);
  const auto blocked = packBlocked(nchw, s, 4);
  ASSERT_EQ(blocked.size(), 2u * 4 * 2 * 3);
  // (c=1, y=1, x=2) -> block 0, pixel 5, lane 1
  EXPECT_EQ(blocked[(0 * 6 + 5) * 4 + 1], nchw[(1 * 2 + 1) * 3 + 2]);
  // (c=4, y=0, x=1) -> block 1, pixel 1, lane 0; lanes 1..3 of block 1 are padding
  EXPECT_EQ(blocked[(1 * 6 + 1) * 4 + 0], nchw[(4 * 2 + 0) * 3 + 1]);
  for (int p = 0; p < 6; ++p)
    for (int l = 1; l < 4; ++l) EXPECT_EQ(blocked[(6 + p) * 4 + l], 0.0f);
  EXPECT_EQ(unpackBlocked(blocked, s, 4), nchw);
  EXPECT_THROW(packBlocked(std::vector<float>(3), s, 4), InvalidArgument);
}

TEST(Half, ConvertsKnownValuesWithRoundToNearestEven) {
  EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
  EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);               // first value that rounds to infinity
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -26)), 0x0000);
  EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00);      // tie -> even
  EXPECT_EQ(floatToHalf(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);  // tie -> even (up)
  EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(NAN))));
  EXPECT_EQ(halfToFloat(0x7c00), INFINITY);
}

TEST(Half, EveryFiniteHalfRoundTripsExactly) {
  for (std::uint32_t bits = 0; bits < 0x10000u; ++bits) {
    if ((bits & 0x7c00u) == 0x7c00u) continue;  // inf and NaN
    const auto h = static_cast<std::uint16_t>(bits);
    ASSERT_EQ(floatToHalf(halfToFloat(h)), h) << std::hex << bits;
  }
}

class TensorRoundTrip : public ::testing::TestWithParam<KernelConfig> {};

TEST_P(TensorRoundTrip, UploadThenDownloadGivesStoredValues) {
  const KernelConfig config = GetParam();
  auto& rt = testRuntime();
  const Shape s{13, 5, 7};  // 13 channels: a partial block for every CB
  const auto values = randomValues(s.elements(), 7, -100.0f, 100.0f);
  DeviceTensor t = makeTensor(rt, s, config, values);
  EXPECT_EQ(t.paddedElements(), static_cast<std::size_t>(ceilDiv(13, config.cb)) * config.cb * 35);
  EXPECT_EQ(download(rt, t), roundToStorage(values, config.precision));
}

INSTANTIATE_TEST_SUITE_P(Layouts, TensorRoundTrip, ::testing::ValuesIn(allConfigs()), configName);

// A view (the memory plan's slots) is a tensor of its own shape in the first bytes of its
// base's memory: values written through it are the base's first bytes, and it transfers
// only its own bytes.
TEST_P(TensorRoundTrip, ViewSharesTheFirstBytesOfItsBase) {
  const KernelConfig config = GetParam();
  auto& rt = testRuntime();
  const int cb = config.cb;
  const Shape base_shape{2 * cb, 6, 9}, view_shape{cb, 4, 5};
  DeviceTensor base(rt, base_shape, config);
  if (base.isImage()) {  // images have one shape: only a view of the same shape
    EXPECT_THROW(base.viewAs(view_shape), InvalidArgument);
    const DeviceTensor same = base.viewAs(base_shape);
    EXPECT_EQ(same.mem(), base.mem());
    return;
  }
  const auto values = randomValues(view_shape.elements(), 11, -10.0f, 10.0f);
  DeviceTensor view = base.viewAs(view_shape);
  EXPECT_EQ(view.mem(), base.mem());
  EXPECT_EQ(view.bytes(), view.paddedElements() * config.storageBytes());
  EXPECT_LT(view.bytes(), base.bytes());
  upload(rt, values, view);
  EXPECT_EQ(download(rt, view), roundToStorage(values, config.precision));
  // In the blocked layout a view of one block and H×W pixels is the base's first H·W
  // pixels of block 0 read in order: compare through the plain NCHW of both.
  const std::vector<float> whole = download(rt, base);
  const std::vector<float> stored = roundToStorage(values, config.precision);
  for (int c = 0; c < cb; ++c)
    for (int i = 0; i < view_shape.h * view_shape.w; ++i) {
      const int y = i / base_shape.w, x = i % base_shape.w;
      ASSERT_EQ(whole[(static_cast<std::size_t>(c) * base_shape.h + y) * base_shape.w + x],
                stored[static_cast<std::size_t>(c) * view_shape.h * view_shape.w + i])
          << "channel " << c << " pixel " << i;
    }
  EXPECT_THROW(base.viewAs({4 * cb, 6, 9}), InvalidArgument);  // past the base's bytes
  EXPECT_THROW(base.viewAs({0, 6, 9}), InvalidArgument);
  EXPECT_THROW(DeviceTensor().viewAs(view_shape), InvalidArgument);
}

TEST(DeviceTensorErrors, RejectsEmptyShapesAndBadBlocks) {
  auto& rt = testRuntime();
  EXPECT_THROW(DeviceTensor(rt, {0, 4, 4}, rt.defaultConfig()), InvalidArgument);
  EXPECT_THROW(DeviceTensor(rt, {4, -1, 4}, rt.defaultConfig()), InvalidArgument);
  KernelConfig odd;
  odd.cb = 3;
  EXPECT_THROW(DeviceTensor(rt, {4, 4, 4}, odd), InvalidArgument);
  DeviceTensor empty;
  EXPECT_THROW(download(rt, empty), InvalidArgument);
}

}  // namespace
}  // namespace banet::test
