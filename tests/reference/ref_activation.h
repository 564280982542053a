// Reference activations (double precision), the meaning of ops::Activation.
#pragma once

#include <algorithm>
#include <cmath>

#include "host/ops/activation.h"

namespace banet::ref {

inline double activate(double v, ops::Activation act) {
  switch (act) {
    case ops::Activation::kRelu:
      return std::max(v, 0.0);
    case ops::Activation::kRelu6:
      return std::clamp(v, 0.0, 6.0);
    case ops::Activation::kSigmoid:
      return 1.0 / (1.0 + std::exp(-v));
    case ops::Activation::kLeakyRelu:
      return v < 0.0 ? 0.01 * v : v;
    case ops::Activation::kNone:
      break;
  }
  return v;
}

}  // namespace banet::ref
