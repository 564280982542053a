// Naive per-pixel L2 normalisation in NCHW, in double (reference for
// tests/ops/test_l2_normalize.cpp).
#pragma once

#include <vector>

#include "host/tensor/tensor.h"

namespace banet::ref {

// out[c](y, x) = in[c](y, x) / (sqrt(Σ_c in[c](y, x)²) + 1e-5), as BANet-3D's
// `x / (x.norm(dim=1, keepdim=True) + 1e-5)`.
std::vector<float> l2Normalize(const std::vector<float>& in, const Shape& shape);

}  // namespace banet::ref
