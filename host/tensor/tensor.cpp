#include "host/tensor/tensor.h"

#include <cstring>

#include "host/runtime/cl_error.h"
#include "host/tensor/half.h"

namespace banet {

std::string Shape::str() const {
  return std::to_string(c) + "x" + std::to_string(h) + "x" + std::to_string(w);
}

DeviceTensor::DeviceTensor(runtime::Runtime& rt, Shape shape, const KernelConfig& config)
    : shape_(shape), config_(config) {
  if (shape.c <= 0 || shape.h <= 0 || shape.w <= 0)
    throw InvalidArgument("tensor shape " + shape.str() + " has a non-positive dimension");
  config.validate();
  if (isImage())
    memory_ = std::make_shared<const runtime::Buffer>(
        rt.allocateImage(imageWidth(), static_cast<std::size_t>(shape.h), config.halfStorage()));
  else
    memory_ = std::make_shared<const runtime::Buffer>(
        rt.allocate(paddedElements() * config.storageBytes()));
}

DeviceTensor::DeviceTensor(runtime::Buffer memory, Shape shape, const KernelConfig& config)
    : shape_(shape), config_(config) {
  if (shape.c <= 0 || shape.h <= 0 || shape.w <= 0)
    throw InvalidArgument("tensor shape " + shape.str() + " has a non-positive dimension");
  config.validate();
  if (isImage()) throw InvalidArgument("a tensor in a buffer region needs buffer storage");
  if (!memory || memory.bytes() < paddedElements() * config.storageBytes())
    throw InvalidArgument("a tensor of " + shape.str() + " (" +
                          std::to_string(paddedElements() * config.storageBytes()) +
                          " bytes) in a region of " + std::to_string(memory.bytes()) + " bytes");
  memory_ = std::make_shared<const runtime::Buffer>(std::move(memory));
}

DeviceTensor DeviceTensor::viewAs(Shape shape) const {
  return viewAs(shape, config_);
}

DeviceTensor DeviceTensor::viewAs(Shape shape, const KernelConfig& layout) const {
  if (!*this) throw InvalidArgument("a view of an unallocated tensor");
  KernelConfig same_block = layout;
  same_block.cb = config_.cb;
  if (same_block != config_ || (layout.cb != config_.cb && isImage()))
    throw InvalidArgument("a view in layout " + layout.name() + " of a tensor in " +
                          config_.name() + " (only buffers change their channel block)");
  layout.validate();
  if (shape.c <= 0 || shape.h <= 0 || shape.w <= 0)
    throw InvalidArgument("tensor shape " + shape.str() + " has a non-positive dimension");
  if (isImage() && shape != shape_)
    throw InvalidArgument("an image tensor of " + shape_.str() + " cannot hold a view of " +
                          shape.str() + " (images have one shape)");
  DeviceTensor view;
  view.shape_ = shape;
  view.config_ = layout;
  view.memory_ = memory_;
  if (view.bytes() > memory_->bytes())
    throw InvalidArgument("a view of " + shape.str() + " (" + std::to_string(view.bytes()) +
                          " bytes) does not fit a tensor of " + shape_.str() + " (" +
                          std::to_string(memory_->bytes()) + " bytes)");
  return view;
}

std::size_t DeviceTensor::bytes() const {
  if (!memory_) return 0;
  return isImage() ? memory_->bytes() : paddedElements() * config_.storageBytes();
}

const runtime::Buffer& DeviceTensor::memory() const {
  static const runtime::Buffer kNone;  // immutable: what an unallocated tensor has
  return memory_ ? *memory_ : kNone;
}

std::size_t DeviceTensor::paddedElements() const {
  return static_cast<std::size_t>(blocks()) * config_.cb * shape_.h * shape_.w;
}

std::vector<float> packBlocked(const std::vector<float>& nchw, const Shape& s, int cb) {
  if (nchw.size() != s.elements())
    throw InvalidArgument("packBlocked: " + std::to_string(nchw.size()) + " values for shape " +
                          s.str());
  const int blocks = ceilDiv(s.c, cb);
  std::vector<float> out(static_cast<std::size_t>(blocks) * cb * s.h * s.w, 0.0f);
  for (int c = 0; c < s.c; ++c)
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x)
        out[((static_cast<std::size_t>(c / cb) * s.h + y) * s.w + x) * cb + c % cb] =
            nchw[(static_cast<std::size_t>(c) * s.h + y) * s.w + x];
  return out;
}

std::vector<float> unpackBlocked(const std::vector<float>& blocked, const Shape& s, int cb) {
  const int blocks = ceilDiv(s.c, cb);
  if (blocked.size() != static_cast<std::size_t>(blocks) * cb * s.h * s.w)
    throw InvalidArgument("unpackBlocked: size does not match shape " + s.str());
  std::vector<float> out(s.elements());
  for (int c = 0; c < s.c; ++c)
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x)
        out[(static_cast<std::size_t>(c) * s.h + y) * s.w + x] =
            blocked[((static_cast<std::size_t>(c / cb) * s.h + y) * s.w + x) * cb + c % cb];
  return out;
}

std::vector<float> packImage(const std::vector<float>& nchw, const Shape& s) {
  if (nchw.size() != s.elements())
    throw InvalidArgument("packImage: " + std::to_string(nchw.size()) + " values for shape " +
                          s.str());
  const std::size_t row = static_cast<std::size_t>(ceilDiv(s.c, 4)) * s.w * 4;
  std::vector<float> out(row * s.h, 0.0f);
  for (int c = 0; c < s.c; ++c)
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x)
        out[y * row + (static_cast<std::size_t>(c / 4) * s.w + x) * 4 + c % 4] =
            nchw[(static_cast<std::size_t>(c) * s.h + y) * s.w + x];
  return out;
}

std::vector<float> unpackImage(const std::vector<float>& texels, const Shape& s) {
  const std::size_t row = static_cast<std::size_t>(ceilDiv(s.c, 4)) * s.w * 4;
  if (texels.size() != row * s.h)
    throw InvalidArgument("unpackImage: size does not match shape " + s.str());
  std::vector<float> out(s.elements());
  for (int c = 0; c < s.c; ++c)
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x)
        out[(static_cast<std::size_t>(c) * s.h + y) * s.w + x] =
            texels[y * row + (static_cast<std::size_t>(c / 4) * s.w + x) * 4 + c % 4];
  return out;
}

std::vector<unsigned char> toStorage(const std::vector<float>& values, Precision storage) {
  std::vector<unsigned char> bytes;
  if (storage == Precision::kF32) {
    bytes.resize(values.size() * sizeof(float));
    if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  } else {
    bytes.resize(values.size() * 2);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::uint16_t h = floatToHalf(values[i]);
      std::memcpy(bytes.data() + 2 * i, &h, 2);
    }
  }
  return bytes;
}

std::vector<float> fromStorage(const std::vector<unsigned char>& bytes, Precision storage) {
  std::vector<float> values;
  if (storage == Precision::kF32) {
    values.resize(bytes.size() / sizeof(float));
    if (!values.empty()) std::memcpy(values.data(), bytes.data(), values.size() * sizeof(float));
  } else {
    values.resize(bytes.size() / 2);
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::uint16_t h;
      std::memcpy(&h, bytes.data() + 2 * i, 2);
      values[i] = halfToFloat(h);
    }
  }
  return values;
}

void upload(runtime::Runtime& rt, const std::vector<float>& nchw, DeviceTensor& tensor) {
  if (!tensor) throw InvalidArgument("upload into an unallocated tensor");
  const Precision precision = tensor.config().precision;
  if (tensor.isImage()) {
    const auto bytes = toStorage(packImage(nchw, tensor.shape()), precision);
    rt.writeImage(tensor.memory(), tensor.imageWidth(), static_cast<std::size_t>(tensor.shape().h),
                  bytes.data());
    return;
  }
  const auto bytes = toStorage(packBlocked(nchw, tensor.shape(), tensor.config().cb), precision);
  rt.write(tensor.memory(), bytes.data(), bytes.size());
}

std::vector<float> download(runtime::Runtime& rt, const DeviceTensor& tensor) {
  if (!tensor) throw InvalidArgument("download from an unallocated tensor");
  const Precision precision = tensor.config().precision;
  std::vector<unsigned char> bytes(tensor.bytes());
  if (tensor.isImage()) {
    rt.readImage(tensor.memory(), tensor.imageWidth(), static_cast<std::size_t>(tensor.shape().h),
                 bytes.data());
    return unpackImage(fromStorage(bytes, precision), tensor.shape());
  }
  rt.read(tensor.memory(), bytes.data(), bytes.size());
  return unpackBlocked(fromStorage(bytes, precision), tensor.shape(), tensor.config().cb);
}

runtime::Buffer uploadValues(runtime::Runtime& rt, const std::vector<float>& values,
                             const KernelConfig& config) {
  const auto bytes = toStorage(values, config.precision);
  return rt.upload(bytes.data(), bytes.size());
}

runtime::Buffer uploadWeights(runtime::Runtime& rt, const std::vector<float>& values,
                              std::size_t row_blocks, const KernelConfig& config) {
  const std::size_t row_values = row_blocks * static_cast<std::size_t>(config.cb);
  if (row_values == 0 || values.empty() || values.size() % row_values != 0)
    throw InvalidArgument("uploadWeights: " + std::to_string(values.size()) +
                          " values are not whole rows of " + std::to_string(row_blocks) +
                          " blocks of " + std::to_string(config.cb));
  if (config.storage != Storage::kImage) return uploadValues(rt, values, config);
  const std::size_t rows = values.size() / row_values;
  const auto bytes = toStorage(values, config.precision);
  return rt.uploadImage(row_blocks, rows, config.halfStorage(), bytes.data());
}

}  // namespace banet
