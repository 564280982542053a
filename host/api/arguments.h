// Checks of the C API's arguments and their translation to the C++ library's types. Every
// check throws banet::InvalidArgument with a message naming the argument and the value.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>

#include "banet/banet.h"
#include "host/model/network.h"
#include "host/ops/image_input.h"
#include "host/runtime/kernel_config.h"
#include "host/runtime/runtime.h"

namespace banet::api {

// Image sides the library accepts (the network needs five stride-2 levels; the upper bound
// keeps every size computation far from int overflow).
constexpr int kMinImageSide = BANET_MIN_IMAGE_SIDE;
constexpr int kMaxImageSide = BANET_MAX_IMAGE_SIDE;

// What banet_options asks of the kernel configuration; auto fields are unset.
struct ConfigRequest {
  Precision precision = Precision::kF32;
  int cb = 0;  // 0: auto
  std::optional<Storage> storage;
  std::optional<MulAdd> muladd;
  std::optional<TileClass> tiles;
  std::string spec;  // parseConfigSpec() overrides, applied last
};

// banet_options.max_frames_in_flight: its bounds and what 0 means.
constexpr int kDefaultFramesInFlight = 2;
constexpr int kMaxFramesInFlight = 16;

struct ContextOptions {
  runtime::RuntimeOptions runtime;
  ConfigRequest config;
  int max_frames_in_flight = kDefaultFramesInFlight;
};

// `options` may be NULL (defaults). struct_size must be the size of an earlier version's
// struct (the fields added since keep their defaults) or cover this version's; a larger one (a
// newer header) is accepted and only the fields known here are read. Checks every enum and the
// config spec's syntax.
ContextOptions contextOptions(const banet_options* options);

// The configuration `request` gives on top of `base` (Runtime::defaultConfig(): the
// device's auto choice): the explicit fields, then the spec; image storage with an auto
// channel block gets CB 4, an explicit CB other than 4 with auto storage gets buffers, and
// an explicit conflict throws InvalidArgument naming both requests. Not yet resolved.
KernelConfig requestedConfig(const KernelConfig& base, const ConfigRequest& request);

// A banet_pixel_format field as a caller set it (any int), checked; `name` names the image.
// By reference: loading an out-of-range enum by value is undefined behaviour.
ops::PixelFormat pixelFormat(const banet_pixel_format& field, const std::string& name);
// InvalidArgument unless both sides are within kMinImageSide .. kMaxImageSide.
void requireImageSize(int width, int height, const std::string& name);

// `which` is "left" or "right".
ops::HostImage hostImage(const banet_image* image, const char* which);
void requireSameSize(const ops::HostImage& left, const ops::HostImage& right);

// The planes of `outputs` for an input `width` pixels wide (disparity required).
model::NetworkOutputs outputPlanes(const banet_outputs* outputs, int width);

// Throws InvalidArgument unless `struct_size` (of the struct `what`) is at least `known`.
void requireStructSize(std::size_t struct_size, std::size_t known, const char* what);
// The same for a struct that grew: the sizes it had in earlier versions are accepted too.
void requireStructSize(std::size_t struct_size, std::initializer_list<std::size_t> earlier,
                       std::size_t known, const char* what);

}  // namespace banet::api
