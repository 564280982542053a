#include "tests/reference/ref_context_upsample.h"

#include <algorithm>
#include <cmath>

namespace banet::ref {

std::vector<float> contextUpsample(const std::vector<float>& disparity, const Shape& coarse,
                                   const std::vector<float>& logits) {
  const int h = coarse.h, w = coarse.w, full_h = 4 * h, full_w = 4 * w;
  const std::size_t plane = static_cast<std::size_t>(full_h) * full_w;
  std::vector<float> out(plane);
  for (int y = 0; y < full_h; ++y)
    for (int x = 0; x < full_w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * full_w + x;
      double lmax = -INFINITY;
      for (int k = 0; k < 9; ++k) lmax = std::max(lmax, static_cast<double>(logits[k * plane + p]));
      double sum = 0.0, weighted = 0.0;
      for (int k = 0; k < 9; ++k) {
        const double e = std::exp(logits[k * plane + p] - lmax);
        const int cy = y / 4 + k / 3 - 1, cx = x / 4 + k % 3 - 1;
        const bool inside = cy >= 0 && cy < h && cx >= 0 && cx < w;
        sum += e;
        if (inside) weighted += e * disparity[static_cast<std::size_t>(cy) * w + cx];
      }
      out[p] = static_cast<float>(4.0 * weighted / sum);
    }
  return out;
}

}  // namespace banet::ref
