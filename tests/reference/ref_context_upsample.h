// Naive ×4 context upsampling in NCHW, in double (reference for
// tests/ops/test_context_upsample.cpp).
#pragma once

#include <vector>

#include "host/tensor/tensor.h"

namespace banet::ref {

// disparity is 1×h×w (`coarse`), logits 9×4h×4w; returns 1×4h×4w:
// 4·Σ_k softmax_k(logits)·d0(y/4 + k/3 − 1, x/4 + k%3 − 1), d0 = 0 outside its map.
std::vector<float> contextUpsample(const std::vector<float>& disparity, const Shape& coarse,
                                   const std::vector<float>& logits);

}  // namespace banet::ref
