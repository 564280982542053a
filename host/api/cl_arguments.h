// Checks of banet_compute_cl's OpenCL objects against what they are (clGetMemObjectInfo,
// clGetImageInfo) and their translation to the ops' device images and planes. Every check
// throws banet::InvalidArgument naming the argument and what is wrong with it.
#pragma once

#include "banet/banet_cl.h"
#include "host/model/network.h"
#include "host/ops/crop_output.h"
#include "host/ops/image_input.h"

namespace banet::api {

// `which` is "left" or "right"; the object must belong to `context`.
ops::DeviceImage deviceImage(const banet_cl_image* image, const char* which, cl_context context);
// The planes of `outputs` for a width × height input (disparity required).
model::Network::DeviceOutputs devicePlanes(const banet_cl_outputs* outputs, int width, int height,
                                           cl_context context);

}  // namespace banet::api
