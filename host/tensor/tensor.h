// Device tensors (C, H, W), batch 1, channel-blocked: a buffer [C/cb][H][W][cb], or (image
// storage, cb = 4) an RGBA image2d of ceil(C/4)·W × H texels whose texel (b·W + x, y) holds
// channels 4b..4b+3 of pixel (y, x). Channels are padded to a whole block; padding lanes
// hold zeros, and every kernel keeps them zero, so a reader may load whole blocks. Ops see
// a tensor only as a kernel argument (arg()): which storage it has is the kernels' business.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "host/runtime/buffer.h"
#include "host/runtime/kernel_config.h"
#include "host/runtime/runtime.h"

namespace banet {

struct Shape {
  int c = 0, h = 0, w = 0;
  bool operator==(const Shape& o) const { return c == o.c && h == o.h && w == o.w; }
  bool operator!=(const Shape& o) const { return !(*this == o); }
  std::size_t elements() const { return static_cast<std::size_t>(c) * h * w; }
  std::string str() const;  // "32x120x160"
};

inline int ceilDiv(int a, int b) {
  return (a + b - 1) / b;
}

class DeviceTensor {
 public:
  DeviceTensor() = default;
  // Zero-filled tensor; throws InvalidArgument for a non-positive dimension.
  DeviceTensor(runtime::Runtime& rt, Shape shape, const KernelConfig& config);
  // A tensor in `memory` (a region of the memory plan's arena, host/model/arena_plan.h),
  // holding what the memory holds. Buffer storage only; throws InvalidArgument when the
  // memory is smaller than the tensor.
  DeviceTensor(runtime::Buffer memory, Shape shape, const KernelConfig& config);
  DeviceTensor(DeviceTensor&&) = default;
  DeviceTensor& operator=(DeviceTensor&&) = default;
  DeviceTensor(const DeviceTensor&) = delete;
  DeviceTensor& operator=(const DeviceTensor&) = delete;

  // A tensor of `shape` in the first bytes of this one's memory, which the two then share
  // (the memory plan's slots, host/model/tensor_plan.h). Buffer storage only, unless the
  // shape is this one's; throws InvalidArgument when it does not fit. Padding lanes of the
  // view read whatever the memory holds: views of another shape need whole blocks.
  DeviceTensor viewAs(Shape shape) const;
  // The same in another channel block (`layout`: this config with another cb, buffer storage
  // only): a narrow tensor (kNarrowBlock lanes) in a slot of the config's block, or one.
  DeviceTensor viewAs(Shape shape, const KernelConfig& layout) const;

  const Shape& shape() const { return shape_; }
  const KernelConfig& config() const { return config_; }
  int blocks() const { return ceilDiv(shape_.c, config_.cb); }
  // Elements including the zero padding lanes.
  std::size_t paddedElements() const;
  // This tensor's bytes (of a view: its own, not its memory's).
  std::size_t bytes() const;
  bool isImage() const { return config_.storage == Storage::kImage; }
  // The memory object (a buffer or an image), for aliasing checks and transfers.
  cl_mem mem() const { return memory_ ? memory_->get() : nullptr; }
  const runtime::Buffer& memory() const;
  // TENSOR_IN / TENSOR_OUT of cl_kernels/common.clh: the memory object, height, width.
  runtime::TensorArg arg() const { return {mem(), shape_.h, shape_.w}; }
  // Image size in texels: ceil(C/4)·W × H.
  std::size_t imageWidth() const { return static_cast<std::size_t>(blocks()) * shape_.w; }
  explicit operator bool() const { return memory_ && *memory_; }

 private:
  Shape shape_;
  KernelConfig config_;
  std::shared_ptr<const runtime::Buffer> memory_;  // shared with its views
};

// Host-side layout conversion: plain NCHW floats <-> the blocked buffer layout, in fp32.
std::vector<float> packBlocked(const std::vector<float>& nchw, const Shape& shape, int cb);
std::vector<float> unpackBlocked(const std::vector<float>& blocked, const Shape& shape, int cb);
// The same for the image layout: texel rows [H][ceil(C/4)·W][4].
std::vector<float> packImage(const std::vector<float>& nchw, const Shape& shape);
std::vector<float> unpackImage(const std::vector<float>& texels, const Shape& shape);

// Upload/download in NCHW order, converting layout and storage precision.
void upload(runtime::Runtime& rt, const std::vector<float>& nchw, DeviceTensor& tensor);
std::vector<float> download(runtime::Runtime& rt, const DeviceTensor& tensor);

// Storage-precision bytes of fp32 values (fp16 rounds to nearest even).
std::vector<unsigned char> toStorage(const std::vector<float>& values, Precision storage);
std::vector<float> fromStorage(const std::vector<unsigned char>& bytes, Precision storage);

// Device buffer holding `values` in the storage precision of `config` (weights, biases).
runtime::Buffer uploadValues(runtime::Runtime& rt, const std::vector<float>& values,
                             const KernelConfig& config);
// Packed weights, rows of `row_blocks` blocks of CB values, as WEIGHTS(w) of
// cl_kernels/common.clh reads them: with image storage an RGBA image of row_blocks x rows
// texels (a block per texel), else a buffer as uploadValues. Throws InvalidArgument when the
// values are not whole rows.
runtime::Buffer uploadWeights(runtime::Runtime& rt, const std::vector<float>& values,
                              std::size_t row_blocks, const KernelConfig& config);

}  // namespace banet
