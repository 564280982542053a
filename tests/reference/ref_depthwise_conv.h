// Naive depthwise 3×3 convolution in NCHW, accumulated in double (reference for
// tests/ops/test_depthwise_conv.cpp).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/tensor/tensor.h"

namespace banet::ref {

// out[c] = act(conv3x3(in[c], weight [c][1][3][3], stride, pad 1) + bias[c] + residual[c])
std::vector<float> depthwiseConv3x3(const std::vector<float>& in, const Shape& in_shape,
                                    const std::vector<float>& weight,
                                    const std::vector<float>& bias, int stride, ops::Activation act,
                                    const std::vector<float>& residual = {});

}  // namespace banet::ref
