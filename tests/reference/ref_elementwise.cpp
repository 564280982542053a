#include "tests/reference/ref_elementwise.h"

#include "tests/reference/ref_activation.h"

namespace banet::ref {

std::vector<float> elementwise(const std::vector<float>& a, const std::vector<float>& b,
                               ops::ElementwiseKind kind, ops::Activation act) {
  std::vector<float> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x = a[i], y = b[i];
    const double v = kind == ops::ElementwiseKind::kMultiply ? x * y : x + y;
    out[i] = static_cast<float>(activate(v, act));
  }
  return out;
}

}  // namespace banet::ref
