#include "tests/support/padding_lanes.h"

namespace banet::test {

std::vector<float> downloadRaw(runtime::Runtime& rt, const DeviceTensor& tensor) {
  std::vector<unsigned char> bytes(tensor.bytes());
  if (!tensor.isImage()) {
    rt.read(tensor.memory(), bytes.data(), bytes.size());
    return fromStorage(bytes, tensor.config().precision);
  }
  // Texel rows [H][B·W][4] -> [B][H][W][4].
  const Shape& s = tensor.shape();
  rt.readImage(tensor.memory(), tensor.imageWidth(), static_cast<std::size_t>(s.h), bytes.data());
  const std::vector<float> texels = fromStorage(bytes, tensor.config().precision);
  std::vector<float> raw(texels.size());
  const std::size_t w = static_cast<std::size_t>(s.w), h = static_cast<std::size_t>(s.h);
  for (std::size_t b = 0; b < static_cast<std::size_t>(tensor.blocks()); ++b)
    for (std::size_t y = 0; y < h; ++y)
      for (std::size_t x = 0; x < w; ++x)
        for (std::size_t l = 0; l < 4; ++l)
          raw[((b * h + y) * w + x) * 4 + l] =
              texels[(y * tensor.imageWidth() + b * w + x) * 4 + l];
  return raw;
}

void fillRawBytes(runtime::Runtime& rt, const DeviceTensor& tensor, unsigned char byte) {
  const std::vector<unsigned char> bytes(tensor.bytes(), byte);
  if (tensor.isImage())
    rt.writeImage(tensor.memory(), tensor.imageWidth(), static_cast<std::size_t>(tensor.shape().h),
                  bytes.data());
  else
    rt.write(tensor.memory(), bytes.data(), bytes.size());
}

::testing::AssertionResult paddingLanesZero(const std::vector<float>& raw,
                                            const DeviceTensor& tensor) {
  const Shape& s = tensor.shape();
  const int cb = tensor.config().cb;
  const std::size_t pixels = static_cast<std::size_t>(s.h) * s.w;
  for (int c = s.c; c < tensor.blocks() * cb; ++c)
    for (std::size_t p = 0; p < pixels; ++p) {
      const float v = raw[(static_cast<std::size_t>(c / cb) * pixels + p) * cb + c % cb];
      if (v != 0.0f)
        return ::testing::AssertionFailure() << "padding lane " << c << " at pixel (y,x)=("
                                             << p / s.w << "," << p % s.w << ") holds " << v;
    }
  return ::testing::AssertionSuccess();
}

}  // namespace banet::test
