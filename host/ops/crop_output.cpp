#include "host/ops/crop_output.h"

#include <algorithm>

#include "host/runtime/cl_error.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 8;  // TW in cl_kernels/crop_output.cl
const std::string kOp = "crop_output";
}  // namespace

CropOutput::CropOutput(runtime::Runtime& rt, const KernelConfig& config)
    : rt_(rt), config_(config) {
  kernel_ = rt.kernel("crop_output", "crop_plane", config,
                      KernelDefines{{"TW", tileWidth(rt.resolve(config), kTileWidth)}});
}

void CropOutput::check(const DeviceTensor& padded, int width, int height, int channel) const {
  require(static_cast<bool>(padded), kOp, "input tensor is not allocated");
  const ImagePadding pad = imagePadding(width, height);
  const int c = padded.shape().c;
  require(channel >= 0 && channel < c, kOp,
          "channel " + std::to_string(channel) + " is outside the input's " + std::to_string(c) +
              " channels");
  requireTensor(padded, kOp, "input", {c, pad.paddedHeight(height), pad.paddedWidth(width)},
                config_);
}

void CropOutput::enqueue(const DeviceTensor& padded, int width, int height, int channel,
                         const std::string& label) {
  check(padded, width, height, channel);
  const std::size_t bytes = static_cast<std::size_t>(width) * height * sizeof(float);
  // A smaller crop reuses the buffer; a kernel still reading an old, released buffer keeps
  // it alive until it finishes (OpenCL defers the release).
  if (!plane_ || plane_.bytes() < bytes) plane_ = rt_.allocate(bytes);
  width_ = width;
  height_ = height;
  const ImagePadding pad = imagePadding(width, height);
  kernel_.setArgs(padded.arg(), channel, plane_, cl_ulong{0}, width, width, height, pad.left,
                  pad.top);
  launch(kernel_, width, height, label);
}

void CropOutput::enqueueInto(const DeviceTensor& padded, int width, int height, int channel,
                             const DevicePlane& dst, const std::string& label) {
  check(padded, width, height, channel);
  require(dst.memory != nullptr, kOp, "destination is null");
  const ImagePadding pad = imagePadding(width, height);
  if (dst.image) {
    if (!image_kernel_)
      image_kernel_ = rt_.kernel(
          "crop_output", "crop_plane", config_,
          KernelDefines{{"TW", tileWidth(rt_.resolve(config_), kTileWidth)}, {"DST_IMAGE", 1}});
    image_kernel_.setArgs(padded.arg(), channel, dst.memory, cl_ulong{0}, cl_int{0}, width, height,
                          pad.left, pad.top);
    launch(image_kernel_, width, height, label);
    return;
  }
  require(dst.pitch % sizeof(float) == 0 && dst.offset % sizeof(float) == 0 &&
              dst.pitch >= static_cast<std::size_t>(width) * sizeof(float),
          kOp,
          "pitch " + std::to_string(dst.pitch) + " and offset " + std::to_string(dst.offset) +
              " must be multiples of 4 bytes, the pitch at least a row of " +
              std::to_string(width) + " floats");
  kernel_.setArgs(padded.arg(), channel, dst.memory,
                  static_cast<cl_ulong>(dst.offset / sizeof(float)),
                  static_cast<cl_int>(dst.pitch / sizeof(float)), width, height, pad.left, pad.top);
  launch(kernel_, width, height, label);
}

void CropOutput::launch(const runtime::Kernel& kernel, int width, int height,
                        const std::string& label) {
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(width, tileWidth(kernel.config(), kTileWidth)));
  const std::size_t rows = static_cast<std::size_t>(height);
  rt_.launch(kernel, runtime::Range(tiles, rows),
             runtime::Range(std::min<std::size_t>(tiles, 16), std::min<std::size_t>(rows, 4)),
             label);
}

EventHandle CropOutput::readAsync(float* dst, std::ptrdiff_t stride) const {
  require(width_ > 0, kOp, "read before any crop was enqueued");
  require(dst != nullptr, kOp, "destination is null");
  const std::size_t row_bytes = static_cast<std::size_t>(width_) * sizeof(float);
  require(stride >= static_cast<std::ptrdiff_t>(row_bytes), kOp,
          "stride of " + std::to_string(stride) + " bytes is less than a row of " +
              std::to_string(width_) + " floats");
  return rt_.readRowsAsync(plane_, dst, row_bytes, static_cast<std::size_t>(height_),
                           static_cast<std::size_t>(stride));
}

void CropOutput::read(float* dst, std::ptrdiff_t stride) const {
  rt_.wait(readAsync(dst, stride), kOp);
}

}  // namespace banet::ops
