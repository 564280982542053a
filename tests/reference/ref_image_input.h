// Naive image conversion, edge-replication padding and crop in plain loops (reference for
// tests/ops/test_image_input.cpp and tests/ops/test_crop_output.cpp).
#pragma once

#include <vector>

#include "host/ops/image_input.h"
#include "host/tensor/tensor.h"

namespace banet::ref {

// 3×H×W floats in R, G, B order, 0..255; gray is copied to all three planes.
std::vector<float> imagePlanes(const ops::HostImage& image);

// C×H×W -> C×(top+H+bottom)×(left+W+right): the centre copied, each row then extended
// sideways with its end pixels, then the first and last rows copied outwards.
std::vector<float> padReplicate(const std::vector<float>& in, const Shape& s, int left, int right,
                                int top, int bottom);

// Plane `channel` of a C×H×W tensor, rows top..top+height-1, columns left..left+width-1.
std::vector<float> cropPlane(const std::vector<float>& in, const Shape& s, int channel, int left,
                             int top, int width, int height);

}  // namespace banet::ref
