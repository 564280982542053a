#include "host/ops/image_input.h"

#include <algorithm>
#include <cstring>

#include "host/runtime/cl_error.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 8;  // TW in cl_kernels/image_input.cl
const std::string kOp = "image_input";

// Where R, G and B sit within one pixel's bytes.
struct ChannelOffsets {
  int r, g, b;
};

ChannelOffsets channelOffsets(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRGB8:
    case PixelFormat::kRGBA8:
      return {0, 1, 2};
    case PixelFormat::kBGR8:
    case PixelFormat::kBGRA8:
      return {2, 1, 0};
    case PixelFormat::kGray8:
      return {0, 0, 0};  // replicated to three channels
  }
  throw InvalidArgument(kOp + ": unknown pixel format " + std::to_string(static_cast<int>(format)));
}

int padFor(int size) {
  return (kSizeMultiple - size % kSizeMultiple) % kSizeMultiple;
}
}  // namespace

const char* pixelFormatName(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRGB8:
      return "rgb8";
    case PixelFormat::kBGR8:
      return "bgr8";
    case PixelFormat::kRGBA8:
      return "rgba8";
    case PixelFormat::kBGRA8:
      return "bgra8";
    case PixelFormat::kGray8:
      return "gray8";
  }
  return "unknown";
}

int bytesPerPixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::kRGB8:
    case PixelFormat::kBGR8:
      return 3;
    case PixelFormat::kRGBA8:
    case PixelFormat::kBGRA8:
      return 4;
    case PixelFormat::kGray8:
      return 1;
  }
  throw InvalidArgument(kOp + ": unknown pixel format " + std::to_string(static_cast<int>(format)));
}

ImagePadding imagePadding(int width, int height) {
  require(
      width > 0 && height > 0, kOp,
      "image size " + std::to_string(width) + "x" + std::to_string(height) + " must be positive");
  const int pw = padFor(width), ph = padFor(height);
  return {pw / 2, pw - pw / 2, ph / 2, ph - ph / 2};
}

ImageInput::ImageInput(runtime::Runtime& rt, const KernelConfig& config)
    : rt_(rt), config_(config) {
  kernel_ = rt.kernel("image_input", "image_to_tensor", config,
                      KernelDefines{{"TW", tileWidth(rt.resolve(config), kTileWidth)}});
}

Shape ImageInput::outputShape(int width, int height) const {
  const ImagePadding pad = imagePadding(width, height);
  return {3, pad.paddedHeight(height), pad.paddedWidth(width)};
}

void ImageInput::enqueue(const HostImage& image, std::vector<unsigned char>& pixels,
                         DeviceTensor& out, const std::string& label) {
  require(image.data != nullptr, kOp, "image data is null");
  const ImagePadding pad = imagePadding(image.width, image.height);
  const int bpp = bytesPerPixel(image.format);
  const ChannelOffsets offsets = channelOffsets(image.format);
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * bpp;
  require(image.stride >= static_cast<std::ptrdiff_t>(row_bytes), kOp,
          "stride of " + std::to_string(image.stride) + " bytes is less than a row of " +
              std::to_string(row_bytes) + " bytes (" + std::to_string(image.width) + " " +
              pixelFormatName(image.format) + " pixels)");
  const Shape own = outputShape(image.width, image.height);
  requireTensor(out, kOp, "output", own, config_);

  // The caller's rows are copied here, so the upload need not block: the next frame's
  // pixels go up while this one runs. An in-order queue runs the upload after any earlier
  // kernel still reading the staging buffer.
  const std::size_t bytes = row_bytes * static_cast<std::size_t>(image.height);
  pixels.resize(bytes);
  const auto* src = static_cast<const unsigned char*>(image.data);
  for (int y = 0; y < image.height; ++y)
    std::memcpy(pixels.data() + static_cast<std::size_t>(y) * row_bytes,
                src + static_cast<std::ptrdiff_t>(y) * image.stride, row_bytes);
  if (!staging_ || staging_.bytes() < bytes) staging_ = rt_.allocate(bytes);
  rt_.writeAsync(staging_, pixels.data(), bytes);

  kernel_.setArgs(staging_, cl_ulong{0}, static_cast<cl_int>(row_bytes), image.width, image.height,
                  bpp, offsets.r, offsets.g, offsets.b, out.arg(), pad.left, pad.top);
  launch(kernel_, own, label);
}

void ImageInput::enqueue(const DeviceImage& image, DeviceTensor& out, const std::string& label) {
  require(image.memory != nullptr, kOp, "device image is null");
  const ImagePadding pad = imagePadding(image.width, image.height);
  const Shape own = outputShape(image.width, image.height);
  requireTensor(out, kOp, "output", own, config_);
  if (image.image) {
    const runtime::Kernel& k = imageKernel(image.unorm);
    k.setArgs(image.memory, cl_ulong{0}, cl_int{0}, image.width, image.height, cl_int{4},
              image.r_lane, image.g_lane, image.b_lane, out.arg(), pad.left, pad.top);
    launch(k, own, label);
    return;
  }
  const ChannelOffsets offsets = channelOffsets(image.format);
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * bytesPerPixel(image.format);
  require(image.pitch >= row_bytes, kOp,
          "pitch of " + std::to_string(image.pitch) + " bytes is less than a row of " +
              std::to_string(row_bytes) + " bytes");
  kernel_.setArgs(image.memory, static_cast<cl_ulong>(image.offset),
                  static_cast<cl_int>(image.pitch), image.width, image.height,
                  bytesPerPixel(image.format), offsets.r, offsets.g, offsets.b, out.arg(), pad.left,
                  pad.top);
  launch(kernel_, own, label);
}

const runtime::Kernel& ImageInput::imageKernel(bool unorm) {
  runtime::Kernel& k = unorm ? unorm_image_kernel_ : uint_image_kernel_;
  if (!k)
    k = rt_.kernel("image_input", "image_to_tensor", config_,
                   KernelDefines{{"TW", tileWidth(rt_.resolve(config_), kTileWidth)},
                                 {"SRC_IMAGE", unorm ? 1 : 2}});
  return k;
}

void ImageInput::launch(const runtime::Kernel& kernel, const Shape& own, const std::string& label) {
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(own.w, tileWidth(kernel.config(), kTileWidth)));
  const std::size_t rows = static_cast<std::size_t>(own.h);
  rt_.launch(kernel, runtime::Range(tiles, rows),
             runtime::Range(std::min<std::size_t>(tiles, 16), std::min<std::size_t>(rows, 4)),
             label);
}

}  // namespace banet::ops
