// Naive bilinear resize in NCHW, in double (reference for tests/ops/test_resize_bilinear.cpp).
// Written as a tent filter: each output is Σ_i max(0, 1 − |src − i|)·in[i] over every input
// row and column, with src clamped into [0, in − 1]; equal to PyTorch's
// F.interpolate(mode='bilinear', align_corners=False) but without its floor/lambda algebra.
#pragma once

#include <vector>

#include "host/tensor/tensor.h"

namespace banet::ref {

// out = resize(in) to out_h×out_w (+ residual, of the output's shape, when not empty).
std::vector<float> resizeBilinear(const std::vector<float>& in, const Shape& in_shape, int out_h,
                                  int out_w, const std::vector<float>& residual = {});

}  // namespace banet::ref
