#include "tests/reference/ref_bilateral_split.h"

namespace banet::ref {

BilateralSplitResult bilateralSplit(const std::vector<float>& cv, const Shape& s,
                                    const std::vector<float>& attention) {
  BilateralSplitResult r{std::vector<float>(cv.size()), std::vector<float>(cv.size())};
  const std::size_t hw = static_cast<std::size_t>(s.h) * s.w;
  for (std::size_t i = 0; i < cv.size(); ++i) {
    const double a = attention[i % hw];
    r.detail[i] = static_cast<float>(a * cv[i]);
    r.smooth[i] = static_cast<float>((1.0 - a) * cv[i]);
  }
  return r;
}

}  // namespace banet::ref
