#include "tests/reference/ref_resize_bilinear.h"

#include <algorithm>
#include <cmath>

namespace banet::ref {
namespace {

// Weights of every input index for output index `dst` along one axis.
std::vector<double> tentWeights(int dst, int in, int out) {
  const double src = (dst + 0.5) * in / out - 0.5;
  const double clamped = std::clamp(src, 0.0, static_cast<double>(in - 1));
  std::vector<double> w(in);
  for (int i = 0; i < in; ++i) w[i] = std::max(0.0, 1.0 - std::fabs(clamped - i));
  return w;
}

}  // namespace

std::vector<float> resizeBilinear(const std::vector<float>& in, const Shape& s, int out_h,
                                  int out_w, const std::vector<float>& residual) {
  std::vector<float> out(static_cast<std::size_t>(s.c) * out_h * out_w);
  for (int c = 0; c < s.c; ++c)
    for (int y = 0; y < out_h; ++y) {
      const auto wy = tentWeights(y, s.h, out_h);
      for (int x = 0; x < out_w; ++x) {
        const auto wx = tentWeights(x, s.w, out_w);
        double sum = 0;
        for (int iy = 0; iy < s.h; ++iy)
          for (int ix = 0; ix < s.w; ++ix)
            sum += wy[iy] * wx[ix] * in[(static_cast<std::size_t>(c) * s.h + iy) * s.w + ix];
        const std::size_t o = (static_cast<std::size_t>(c) * out_h + y) * out_w + x;
        if (!residual.empty()) sum += residual[o];
        out[o] = static_cast<float>(sum);
      }
    }
  return out;
}

}  // namespace banet::ref
