// Naive fusion + softmax + disparity regression in NCHW, in double (reference for
// tests/ops/test_disparity_regression.cpp).
#pragma once

#include <vector>

#include "host/tensor/tensor.h"

namespace banet::ref {

struct DisparityRegressionResult {
  std::vector<float> disparity;   // Σ_d d·P[d], 1×H×W
  std::vector<float> confidence;  // Σ P[d] over |d − disparity| ≤ 1, 1×H×W
};

// agg0 and agg1 are `shape` (D×H×W), attention is 1×H×W; P = softmax_d(A⊙agg0 + (1−A)⊙agg1).
DisparityRegressionResult disparityRegression(const std::vector<float>& agg0,
                                              const std::vector<float>& agg1,
                                              const std::vector<float>& attention,
                                              const Shape& shape);

}  // namespace banet::ref
