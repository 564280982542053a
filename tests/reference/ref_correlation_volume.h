// Naive correlation volume in NCHW, accumulated in double (reference for
// tests/ops/test_correlation_volume.cpp).
#pragma once

#include <vector>

#include "host/tensor/tensor.h"

namespace banet::ref {

// out[d](y, x) = Σ_c mean_weight[c]·left[c](y, x)·right[c](y, x − d) for x ≥ d, else 0;
// left and right are `in` shaped, out is disparities×H×W.
std::vector<float> correlationVolume(const std::vector<float>& left,
                                     const std::vector<float>& right, const Shape& in,
                                     const std::vector<float>& mean_weight, int disparities);

}  // namespace banet::ref
