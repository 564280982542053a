// Device tensors (C, H, W), batch 1, in the channel-blocked layout [C/cb][H][W][cb].
// Channels are padded to a whole block; padding lanes hold zeros, and every kernel keeps
// them zero, so a reader may load whole blocks.
#pragma once

#include <cstddef>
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

  const Shape& shape() const { return shape_; }
  const KernelConfig& config() const { return config_; }
  int blocks() const { return ceilDiv(shape_.c, config_.cb); }
  // Elements including the zero padding lanes.
  std::size_t paddedElements() const;
  const runtime::Buffer& buffer() const { return buffer_; }
  explicit operator bool() const { return static_cast<bool>(buffer_); }

 private:
  Shape shape_;
  KernelConfig config_;
  runtime::Buffer buffer_;
};

// Host-side layout conversion: plain NCHW floats <-> the blocked layout, in fp32.
std::vector<float> packBlocked(const std::vector<float>& nchw, const Shape& shape, int cb);
std::vector<float> unpackBlocked(const std::vector<float>& blocked, const Shape& shape, int cb);

// Upload/download in NCHW order, converting layout and storage precision.
void upload(runtime::Runtime& rt, const std::vector<float>& nchw, DeviceTensor& tensor);
std::vector<float> download(runtime::Runtime& rt, const DeviceTensor& tensor);

// Storage-precision bytes of fp32 values (fp16 rounds to nearest even).
std::vector<unsigned char> toStorage(const std::vector<float>& values, Precision storage);
std::vector<float> fromStorage(const std::vector<unsigned char>& bytes, Precision storage);

// Device buffer holding `values` in the storage precision of `config` (weights, biases).
runtime::Buffer uploadValues(runtime::Runtime& rt, const std::vector<float>& values,
                             const KernelConfig& config);

}  // namespace banet
