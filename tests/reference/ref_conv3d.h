// Naive dense conv3d in NCDHW, accumulated in double (reference for tests/ops/test_conv3d.cpp).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/tensor/volume.h"

namespace banet::ref {

// out = act(conv(in, weight [cout][cin][k][k][k], stride, pad k/2) + bias + residual), the
// stride and padding alike in depth, height and width; NCDHW in and out.
std::vector<float> conv3d(const std::vector<float>& in, const VolumeShape& in_shape,
                          const std::vector<float>& weight, const std::vector<float>& bias,
                          int cout, int k, int stride, ops::Activation act,
                          const std::vector<float>& residual = {});

}  // namespace banet::ref
