// Naive bilateral split in NCHW, in double (reference for tests/ops/test_bilateral_split.cpp).
#pragma once

#include <vector>

#include "host/tensor/tensor.h"

namespace banet::ref {

struct BilateralSplitResult {
  std::vector<float> detail;  // A ⊙ cv
  std::vector<float> smooth;  // (1 − A) ⊙ cv
};

// cv is `shape`, attention is 1×H×W, broadcast over the channels.
BilateralSplitResult bilateralSplit(const std::vector<float>& cv, const Shape& shape,
                                    const std::vector<float>& attention);

}  // namespace banet::ref
