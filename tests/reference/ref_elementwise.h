// Naive elementwise ops in double (reference for tests/ops/test_elementwise.cpp).
#pragma once

#include <vector>

#include "host/ops/elementwise.h"

namespace banet::ref {

// out[i] = act(a[i] * b[i]) or act(a[i] + b[i]); a and b of one size.
std::vector<float> elementwise(const std::vector<float>& a, const std::vector<float>& b,
                               ops::ElementwiseKind kind, ops::Activation act);

}  // namespace banet::ref
