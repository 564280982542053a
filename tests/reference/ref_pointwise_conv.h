// 1×1 convolution in NCHW as an Eigen matrix product in double, independent of the kernel's
// loop structure (reference for tests/ops/test_pointwise_conv.cpp).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/tensor/tensor.h"

namespace banet::ref {

// out = act(weight [cout][cin] · in [cin][H·W] + bias + residual)
std::vector<float> pointwiseConv(const std::vector<float>& in, const Shape& in_shape,
                                 const std::vector<float>& weight, const std::vector<float>& bias,
                                 int cout, ops::Activation act,
                                 const std::vector<float>& residual = {});

}  // namespace banet::ref
