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

void CropOutput::enqueue(const DeviceTensor& padded, int width, int height, int channel,
                         const std::string& label) {
  require(static_cast<bool>(padded), kOp, "input tensor is not allocated");
  const ImagePadding pad = imagePadding(width, height);
  const int c = padded.shape().c;
  require(channel >= 0 && channel < c, kOp,
          "channel " + std::to_string(channel) + " is outside the input's " + std::to_string(c) +
              " channels");
  requireTensor(padded, kOp, "input", {c, pad.paddedHeight(height), pad.paddedWidth(width)},
                config_);

  const std::size_t bytes = static_cast<std::size_t>(width) * height * sizeof(float);
  // A smaller crop reuses the buffer; a kernel still reading an old, released buffer keeps
  // it alive until it finishes (OpenCL defers the release).
  if (!plane_ || plane_.bytes() < bytes) plane_ = rt_.allocate(bytes);
  width_ = width;
  height_ = height;
  kernel_.setArgs(padded.arg(), channel, plane_, width, height, pad.left, pad.top);
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(width, tileWidth(kernel_.config(), kTileWidth)));
  const std::size_t rows = static_cast<std::size_t>(height);
  rt_.launch(kernel_, runtime::Range(tiles, rows),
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
