// Network input: a host image (8-bit RGB / BGR / RGBA / BGRA / gray) becomes a 3-channel
// float tensor in R, G, B order with values 0..255 (BANet does no normalisation), padded
// by edge replication to a multiple of 32 and centred as the BANet authors pad.
// Kernel: cl_kernels/image_input.cl.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "host/ops/op_common.h"

namespace banet::ops {

// Byte layouts of one pixel; the C API maps its format codes to these.
enum class PixelFormat : int { kRGB8 = 0, kBGR8 = 1, kRGBA8 = 2, kBGRA8 = 3, kGray8 = 4 };

const char* pixelFormatName(PixelFormat format);
// 3, 3, 4, 4, 1; throws InvalidArgument for a value outside the enum.
int bytesPerPixel(PixelFormat format);

// A caller's image, not owned: `height` rows of `width` pixels, rows `stride` bytes apart
// (stride >= width · bytesPerPixel; the last row need only hold its pixels).
struct HostImage {
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;
  PixelFormat format = PixelFormat::kRGB8;
  const std::uint8_t* data = nullptr;
};

// An application's 8-bit image already on the device (banet_compute_cl), not owned: a
// buffer of `height` rows `pitch` bytes apart from byte `offset`, pixels laid out as
// `format`; or (`image`) an image2d_t of CL_UNORM_INT8 (`unorm`) or CL_UNSIGNED_INT8 texels
// whose R, G and B are lanes r_lane, g_lane, b_lane of the texel read_image returns (0, 1, 2
// for CL_RGBA and CL_BGRA images, 0, 0, 0 for CL_R). The C API checks it against the object.
struct DeviceImage {
  cl_mem memory = nullptr;
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::kRGBA8;  // buffers
  std::size_t pitch = 0, offset = 0;         // buffers, in bytes
  bool image = false;
  bool unorm = true;
  int r_lane = 0, g_lane = 1, b_lane = 2;  // images
};

// The network needs sizes divisible by 32 (five stride-2 levels).
constexpr int kSizeMultiple = 32;

// Replicated border added around a width × height image, as the official evaluation
// pads: pw = (32 − W % 32) % 32, left = pw / 2, right = pw − left; likewise top/bottom.
// The crop back (host/ops/crop_output.h) uses the same numbers.
struct ImagePadding {
  int left = 0, right = 0, top = 0, bottom = 0;
  int paddedWidth(int width) const { return width + left + right; }
  int paddedHeight(int height) const { return height + top + bottom; }
};
// Throws InvalidArgument for a non-positive size.
ImagePadding imagePadding(int width, int height);

class ImageInput {
 public:
  ImageInput(runtime::Runtime& rt, const KernelConfig& config);

  // {3, padded height, padded width}.
  Shape outputShape(int width, int height) const;
  // Packs the image's rows tightly into `pixels` (the caller's, resized here), enqueues their
  // upload into a device buffer reused while it is big enough, and the conversion + padding
  // into `out`; waits for nothing. The caller may free `image.data` on return, but must keep
  // `pixels` untouched until the queue has passed the upload (a later command waited for).
  void enqueue(const HostImage& image, std::vector<unsigned char>& pixels, DeviceTensor& out,
               const std::string& label = "image_input");
  // The device buffer the uploads go to from now on (a region of the network's arena,
  // host/model/arena_plan.h), reused while big enough as the op's own would be; an empty
  // one drops it, and the op allocates its own when next needed.
  void useStaging(runtime::Buffer staging) { staging_ = std::move(staging); }
  // The same conversion straight from an application's device image: no host copy.
  void enqueue(const DeviceImage& image, DeviceTensor& out,
               const std::string& label = "image_input");

 private:
  runtime::Runtime& rt_;
  KernelConfig config_;
  // The conversion from image2d_t sources, built when first used.
  const runtime::Kernel& imageKernel(bool unorm);
  void launch(const runtime::Kernel& kernel, const Shape& own, const std::string& label);

  runtime::Kernel kernel_;
  runtime::Kernel unorm_image_kernel_, uint_image_kernel_;
  runtime::Buffer staging_;  // raw pixel bytes, width · bpp per row
};

}  // namespace banet::ops
