#include "tests/reference/ref_correlation_volume.h"

namespace banet::ref {

std::vector<float> correlationVolume(const std::vector<float>& left,
                                     const std::vector<float>& right, const Shape& s,
                                     const std::vector<float>& mean_weight, int disparities) {
  std::vector<float> out(static_cast<std::size_t>(disparities) * s.h * s.w, 0.0f);
  for (int d = 0; d < disparities; ++d)
    for (int y = 0; y < s.h; ++y)
      for (int x = d; x < s.w; ++x) {
        double sum = 0.0;
        for (int c = 0; c < s.c; ++c) {
          const std::size_t row = (static_cast<std::size_t>(c) * s.h + y) * s.w;
          sum += static_cast<double>(mean_weight[c]) * left[row + x] * right[row + x - d];
        }
        out[(static_cast<std::size_t>(d) * s.h + y) * s.w + x] = static_cast<float>(sum);
      }
  return out;
}

}  // namespace banet::ref
