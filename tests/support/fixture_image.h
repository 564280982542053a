// The 8-bit RGB image of a fixture input: tools/make_fixtures.py and make_model_golden.py
// store the integers 0..255 of the network's 8-bit input as float NCHW [1, 3, H, W].
// Header-only (GoogleTest only), so the public-API tests can use it without the internal
// test support library.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace banet::test {

// Tightly packed R, G, B; a value that is not an integer in 0..255 fails the test.
inline std::vector<std::uint8_t> fixtureRgb8(const std::vector<float>& nchw, int height,
                                             int width) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(height) * width * 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const float v = nchw[(static_cast<std::size_t>(c) * height + y) * width + x];
        EXPECT_TRUE(v >= 0 && v <= 255 && v == std::floor(v)) << "input value " << v;
        rgb[(static_cast<std::size_t>(y) * width + x) * 3 + c] = static_cast<std::uint8_t>(v);
      }
  return rgb;
}

}  // namespace banet::test
