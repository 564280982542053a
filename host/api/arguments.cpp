#include "host/api/arguments.h"

#include <cstring>
#include <string>

#include "host/runtime/cl_error.h"

namespace banet::api {
namespace {

// An enum field read as the int it holds: a caller may store any value there, and loading
// a C++ enum outside its range is undefined, so the checks compare plain ints.
template <typename Enum>
int enumValue(const Enum& field) {
  static_assert(sizeof(Enum) == sizeof(int), "C API enums are int-sized");
  int value = 0;
  std::memcpy(&value, &field, sizeof(value));
  return value;
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

std::string deviceSpec(const banet_options& o) {
  switch (enumValue(o.device)) {
    case BANET_DEVICE_AUTO:
      return {};  // env BANET_DEVICE, else auto
    case BANET_DEVICE_CPU:
      return "cpu";
    case BANET_DEVICE_GPU:
      return "gpu";
    case BANET_DEVICE_EXPLICIT:
      require(o.platform_index >= 0 && o.device_index >= 0,
              "options->platform_index " + std::to_string(o.platform_index) + " and device_index " +
                  std::to_string(o.device_index) + " must not be negative");
      return std::to_string(o.platform_index) + ":" + std::to_string(o.device_index);
    default:
      throw InvalidArgument("options->device " + std::to_string(enumValue(o.device)) +
                            " is not a banet_device_kind");
  }
}

}  // namespace

void requireStructSize(std::size_t struct_size, std::size_t known, const char* what) {
  require(struct_size >= known, std::string(what) + "->struct_size " + std::to_string(struct_size) +
                                    " is smaller than the " + std::to_string(known) +
                                    " bytes of this version's struct (" +
                                    "call its _init function or set sizeof)");
}

ContextOptions contextOptions(const banet_options* options) {
  banet_options o;
  banet_options_init(&o);
  if (options != nullptr) {
    requireStructSize(options->struct_size, sizeof(banet_options), "options");
    std::memcpy(&o, options, sizeof(o));  // the fields this version knows
  }
  ContextOptions out;
  out.runtime.device = deviceSpec(o);
  out.runtime.profiling = o.profiling != 0;
  switch (enumValue(o.precision)) {
    case BANET_PRECISION_FP32:
      out.precision = Precision::kF32;
      break;
    case BANET_PRECISION_FP16_STORAGE:
      out.precision = Precision::kF16Storage;
      break;
    default:
      throw InvalidArgument("options->precision " + std::to_string(enumValue(o.precision)) +
                            " is not a banet_precision");
  }
  if (o.cache_dir != nullptr) out.runtime.cache_dir = o.cache_dir;
  return out;
}

ops::HostImage hostImage(const banet_image* image, const char* which) {
  const std::string name = std::string(which) + " image";
  require(image != nullptr, name + " is NULL");
  const int format = enumValue(image->format);
  require(format >= BANET_PIXEL_RGB8 && format <= BANET_PIXEL_GRAY8,
          name + " has pixel format " + std::to_string(format) + ", not a banet_pixel_format");
  require(image->width >= kMinImageSide && image->height >= kMinImageSide &&
              image->width <= kMaxImageSide && image->height <= kMaxImageSide,
          name + " is " + std::to_string(image->width) + "x" + std::to_string(image->height) +
              "; each side must be " + std::to_string(kMinImageSide) + " to " +
              std::to_string(kMaxImageSide) + " pixels");
  require(image->data != nullptr, name + " data is NULL");
  ops::HostImage host;
  host.width = image->width;
  host.height = image->height;
  host.stride = image->stride;
  host.format = static_cast<ops::PixelFormat>(format);
  host.data = image->data;
  const std::ptrdiff_t row =
      static_cast<std::ptrdiff_t>(image->width) * ops::bytesPerPixel(host.format);
  require(image->stride >= row, name + " stride " + std::to_string(image->stride) +
                                    " is less than a row of " + std::to_string(image->width) + " " +
                                    ops::pixelFormatName(host.format) + " pixels (" +
                                    std::to_string(row) + " bytes)");
  return host;
}

void requireSameSize(const ops::HostImage& left, const ops::HostImage& right) {
  require(left.width == right.width && left.height == right.height,
          "left image is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
              ", right image is " + std::to_string(right.width) + "x" +
              std::to_string(right.height) + "; they must have one size");
}

model::Banet2dOutputs outputPlanes(const banet_outputs* outputs, int width) {
  require(outputs != nullptr, "outputs is NULL");
  requireStructSize(outputs->struct_size, sizeof(banet_outputs), "outputs");
  require(outputs->disparity.data != nullptr,
          "outputs->disparity.data is NULL (the disparity is required)");
  const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(width) * sizeof(float);
  model::Banet2dOutputs planes;
  const struct {
    const banet_plane& in;
    model::OutputPlane& out;
    const char* name;
  } all[] = {{outputs->disparity, planes.disparity, "disparity"},
             {outputs->confidence, planes.confidence, "confidence"},
             {outputs->attention, planes.attention, "attention"}};
  for (const auto& p : all) {
    if (p.in.data == nullptr) continue;  // not wanted
    require(p.in.stride >= row, std::string("outputs->") + p.name + ".stride " +
                                    std::to_string(p.in.stride) + " is less than a row of " +
                                    std::to_string(width) + " floats (" + std::to_string(row) +
                                    " bytes)");
    p.out = {p.in.data, p.in.stride};
  }
  return planes;
}

}  // namespace banet::api
