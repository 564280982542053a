#include "tests/reference/ref_image_input.h"

namespace banet::ref {

std::vector<float> imagePlanes(const ops::HostImage& image) {
  const std::size_t w = image.width, h = image.height, plane = w * h;
  std::vector<float> out(3 * plane);
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      const std::uint8_t* row = image.data + y * image.stride;
      float r = 0, g = 0, b = 0;
      switch (image.format) {
        case ops::PixelFormat::kRGB8:
          r = row[3 * x], g = row[3 * x + 1], b = row[3 * x + 2];
          break;
        case ops::PixelFormat::kBGR8:
          b = row[3 * x], g = row[3 * x + 1], r = row[3 * x + 2];
          break;
        case ops::PixelFormat::kRGBA8:
          r = row[4 * x], g = row[4 * x + 1], b = row[4 * x + 2];
          break;
        case ops::PixelFormat::kBGRA8:
          b = row[4 * x], g = row[4 * x + 1], r = row[4 * x + 2];
          break;
        case ops::PixelFormat::kGray8:
          r = g = b = row[x];
          break;
      }
      out[y * w + x] = r;
      out[plane + y * w + x] = g;
      out[2 * plane + y * w + x] = b;
    }
  return out;
}

std::vector<float> padReplicate(const std::vector<float>& in, const Shape& s, int left, int right,
                                int top, int bottom) {
  const std::size_t ow = left + s.w + right, oh = top + s.h + bottom;
  std::vector<float> out(s.c * oh * ow);
  for (std::size_t c = 0; c < static_cast<std::size_t>(s.c); ++c) {
    float* plane = out.data() + c * oh * ow;
    for (int y = 0; y < s.h; ++y) {
      float* row = plane + (top + y) * ow;
      for (int x = 0; x < s.w; ++x) row[left + x] = in[(c * s.h + y) * s.w + x];
      for (int x = 0; x < left; ++x) row[x] = row[left];
      for (int x = 0; x < right; ++x) row[left + s.w + x] = row[left + s.w - 1];
    }
    for (int y = 0; y < top; ++y)
      for (std::size_t x = 0; x < ow; ++x) plane[y * ow + x] = plane[top * ow + x];
    for (int y = 0; y < bottom; ++y)
      for (std::size_t x = 0; x < ow; ++x)
        plane[(top + s.h + y) * ow + x] = plane[(top + s.h - 1) * ow + x];
  }
  return out;
}

std::vector<float> cropPlane(const std::vector<float>& in, const Shape& s, int channel, int left,
                             int top, int width, int height) {
  std::vector<float> out(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      out[static_cast<std::size_t>(y) * width + x] =
          in[(static_cast<std::size_t>(channel) * s.h + top + y) * s.w + left + x];
  return out;
}

}  // namespace banet::ref
