// Naive transposed conv3d (scatter form) in NCDHW, accumulated in double (reference for
// tests/ops/test_conv_transpose3d.cpp).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/tensor/volume.h"

namespace banet::ref {

// out = act(convT(in, weight [cin][cout][k][k][k], stride, padding) + bias + residual),
// as PyTorch's ConvTranspose3d with output_padding 0, the same in every dimension.
std::vector<float> convTranspose3d(const std::vector<float>& in, const VolumeShape& in_shape,
                                   const std::vector<float>& weight, const std::vector<float>& bias,
                                   int cout, int k, int stride, int padding, ops::Activation act,
                                   const std::vector<float>& residual = {});

}  // namespace banet::ref
