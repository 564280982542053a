// Network output back to the caller's image size: one channel of a tensor padded by
// ImageInput (host/ops/image_input.h) is cropped to width × height on the device, then
// read into caller memory with any row stride. Kernel: cl_kernels/crop_output.cl.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "host/ops/image_input.h"
#include "host/ops/op_common.h"

namespace banet::ops {

// An application's float plane on the device (banet_compute_cl), not owned: a buffer of
// rows `pitch` bytes apart from byte `offset` (both multiples of 4), or (`image`) an
// image2d_t of CL_R CL_FLOAT texels. The C API checks it against the object.
struct DevicePlane {
  cl_mem memory = nullptr;
  bool image = false;
  std::size_t pitch = 0, offset = 0;  // buffers
};

class CropOutput {
 public:
  CropOutput(runtime::Runtime& rt, const KernelConfig& config);

  // Enqueues the crop of `channel` of `padded` (H×W = the padded size of width × height,
  // see imagePadding) into this op's dense fp32 plane, a device buffer reused while it is
  // big enough; does not wait.
  void enqueue(const DeviceTensor& padded, int width, int height, int channel = 0,
               const std::string& label = "crop_output");
  // Enqueues the copy of the last crop to `dst`: height rows of width floats whose starts
  // are `stride` bytes apart (stride >= width · 4; bytes between rows untouched). `dst`
  // holds them once Runtime::wait on the returned event returns; read() waits at once.
  EventHandle readAsync(float* dst, std::ptrdiff_t stride) const;
  void read(float* dst, std::ptrdiff_t stride) const;
  // The crop straight into an application's plane of width × height: no host copy, no
  // wait.
  void enqueueInto(const DeviceTensor& padded, int width, int height, int channel,
                   const DevicePlane& dst, const std::string& label = "crop_output");

  // The device buffer the crops go to from now on (a region of the network's arena),
  // reused while big enough as the op's own would be; an empty one drops it.
  void usePlane(runtime::Buffer plane) { plane_ = std::move(plane); }

  int width() const { return width_; }
  int height() const { return height_; }
  // The dense plane on the device (width · height floats) for a consumer that stays there.
  const runtime::Buffer& plane() const { return plane_; }

 private:
  runtime::Runtime& rt_;
  KernelConfig config_;
  void check(const DeviceTensor& padded, int width, int height, int channel) const;
  void launch(const runtime::Kernel& kernel, int width, int height, const std::string& label);

  runtime::Kernel kernel_;
  runtime::Kernel image_kernel_;  // DST_IMAGE, built when first used
  runtime::Buffer plane_;
  int width_ = 0, height_ = 0;  // of the last crop; 0 before the first
};

}  // namespace banet::ops
