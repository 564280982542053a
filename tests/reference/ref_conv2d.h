// Naive dense conv2d in NCHW, accumulated in double (reference for tests/ops/test_conv2d.cpp).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/tensor/tensor.h"

namespace banet::ref {

// out = act(conv(in, weight [cout][cin][k][k], stride, pad k/2) + bias + residual)
std::vector<float> conv2d(const std::vector<float>& in, const Shape& in_shape,
                          const std::vector<float>& weight, const std::vector<float>& bias,
                          int cout, int k, int stride, ops::Activation act,
                          const std::vector<float>& residual = {});

}  // namespace banet::ref
