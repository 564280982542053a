// Naive transposed conv2d in NCHW, accumulated in double, written in the scatter form of its
// definition (each input pixel adds w·x to the outputs it covers), so it shares no index
// algebra with the gather kernel (reference for tests/ops/test_conv_transpose2d.cpp).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/tensor/tensor.h"

namespace banet::ref {

// out = act(convT(in, weight [cin][cout][k][k], stride, padding, output_padding) + bias +
// residual); output size (in − 1)·stride − 2·padding + k + output_padding.
std::vector<float> convTranspose2d(const std::vector<float>& in, const Shape& in_shape,
                                   const std::vector<float>& weight, const std::vector<float>& bias,
                                   int cout, int k, int stride, int padding, int output_padding,
                                   ops::Activation act, const std::vector<float>& residual = {});

}  // namespace banet::ref
