#include "tests/support/padding_lanes.h"

namespace banet::test {

std::vector<float> downloadRaw(runtime::Runtime& rt, const DeviceTensor& tensor) {
  std::vector<unsigned char> bytes(tensor.buffer().bytes());
  rt.read(tensor.buffer(), bytes.data(), bytes.size());
  return fromStorage(bytes, tensor.config().storage);
}

void fillRawBytes(runtime::Runtime& rt, const DeviceTensor& tensor, unsigned char byte) {
  const std::vector<unsigned char> bytes(tensor.buffer().bytes(), byte);
  rt.write(tensor.buffer(), bytes.data(), bytes.size());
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
