// Checks of the C API's arguments and their translation to the C++ library's types. Every
// check throws banet::InvalidArgument with a message naming the argument and the value.
#pragma once

#include "banet/banet.h"
#include "host/model/banet2d.h"
#include "host/ops/image_input.h"
#include "host/runtime/kernel_config.h"
#include "host/runtime/runtime.h"

namespace banet::api {

// Image sides the library accepts (the network needs five stride-2 levels; the upper bound
// keeps every size computation far from int overflow).
constexpr int kMinImageSide = 32;
constexpr int kMaxImageSide = 32768;

struct ContextOptions {
  runtime::RuntimeOptions runtime;
  Precision precision = Precision::kF32;
};

// `options` may be NULL (defaults). struct_size must cover this version's struct; a larger
// one (a newer header) is accepted and only the fields known here are read.
ContextOptions contextOptions(const banet_options* options);

// `which` is "left" or "right".
ops::HostImage hostImage(const banet_image* image, const char* which);
void requireSameSize(const ops::HostImage& left, const ops::HostImage& right);

// The planes of `outputs` for an input `width` pixels wide (disparity required).
model::Banet2dOutputs outputPlanes(const banet_outputs* outputs, int width);

// Throws InvalidArgument unless `struct_size` (of the struct `what`) is at least `known`.
void requireStructSize(std::size_t struct_size, std::size_t known, const char* what);

}  // namespace banet::api
