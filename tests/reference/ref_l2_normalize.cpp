#include "tests/reference/ref_l2_normalize.h"

#include <cmath>

namespace banet::ref {

std::vector<float> l2Normalize(const std::vector<float>& in, const Shape& s) {
  const std::size_t plane = static_cast<std::size_t>(s.h) * s.w;
  std::vector<float> out(in.size());
  for (std::size_t i = 0; i < plane; ++i) {
    double squares = 0.0;
    for (int c = 0; c < s.c; ++c)
      squares += static_cast<double>(in[c * plane + i]) * in[c * plane + i];
    const double scale = 1.0 / (std::sqrt(squares) + 1e-5);
    for (int c = 0; c < s.c; ++c)
      out[c * plane + i] = static_cast<float>(in[c * plane + i] * scale);
  }
  return out;
}

}  // namespace banet::ref
