#include "host/ops/op_common.h"

#include <algorithm>

#include "host/ops/activation.h"
#include "host/runtime/cl_error.h"

namespace banet::ops {

const char* activationName(Activation act) {
  switch (act) {
    case Activation::kNone:
      return "none";
    case Activation::kRelu:
      return "relu";
    case Activation::kRelu6:
      return "relu6";
    case Activation::kSigmoid:
      return "sigmoid";
    case Activation::kLeakyRelu:
      return "leaky_relu";
  }
  return "unknown";
}

void require(bool ok, const std::string& op, const std::string& what) {
  if (!ok) throw InvalidArgument(op + ": " + what);
}

void requireTensor(const DeviceTensor& t, const std::string& op, const std::string& role,
                   const Shape& expected, const KernelConfig& config) {
  require(static_cast<bool>(t), op, role + " tensor is not allocated");
  require(t.shape() == expected, op,
          role + " has shape " + t.shape().str() + ", expected " + expected.str());
  require(t.config().sameFormat(config), op,
          role + " is in layout " + t.config().name() + ", the op was built for " + config.name());
}

void requireVolume(const DeviceTensor& t, const std::string& op, const std::string& role,
                   const VolumeShape& shape, int channels, const KernelConfig& config) {
  require(shape.c == channels && shape.d > 0 && shape.h > 0 && shape.w > 0, op,
          role + " volume " + shape.str() + " must have " + std::to_string(channels) +
              " channels and a positive depth, height and width");
  requireTensor(t, op, role, shape.planes(), config);
}

void requireOutput(const DeviceTensor& out, const Epilogue& epi, const Shape& own,
                   const std::string& op, const KernelConfig& config,
                   std::initializer_list<const DeviceTensor*> inputs) {
  require(static_cast<bool>(out), op, "output tensor is not allocated");
  require(out.config().sameFormat(config), op,
          "output is in layout " + out.config().name() + ", the op was built for " + config.name());
  require(out.shape().h == own.h && out.shape().w == own.w, op,
          "output is " + out.shape().str() + ", expected " + std::to_string(own.h) + "x" +
              std::to_string(own.w) + " pixels");
  require(epi.channel_offset >= 0 && epi.channel_offset + own.c <= out.shape().c, op,
          std::to_string(own.c) + " channels at offset " + std::to_string(epi.channel_offset) +
              " do not fit an output of " + std::to_string(out.shape().c) + " channels");
  if (config.storage == Storage::kImage) {
    // A texel is written whole (cl_kernels/common.clh, storeBlock).
    require(epi.channel_offset % 4 == 0, op,
            "with image storage the channel offset must be a multiple of 4, got " +
                std::to_string(epi.channel_offset));
    require(own.c % 4 == 0 || epi.channel_offset + own.c == out.shape().c, op,
            "with image storage a partial texel (" + std::to_string(own.c) +
                " channels) must end the output tensor");
  }
  if (epi.residual != nullptr) requireTensor(*epi.residual, op, "residual", own, config);
  for (const DeviceTensor* in : inputs)
    require(in == nullptr || !*in || in->mem() != out.mem(), op, "output must not alias an input");
}

void requireWeightCount(const std::string& op, std::size_t got, std::size_t expected,
                        const std::string& layout) {
  require(got == expected, op,
          "weight has " + std::to_string(got) + " values, expected " + std::to_string(expected) +
              " (" + layout + ")");
}

void requireBiasCount(const std::string& op, std::size_t got, int channels) {
  require(got == 0 || got == static_cast<std::size_t>(channels), op,
          "bias has " + std::to_string(got) + " values, expected " + std::to_string(channels));
}

runtime::TensorArg residualArg(const Epilogue& epi, const DeviceTensor& in) {
  return (epi.residual != nullptr ? *epi.residual : in).arg();
}

const runtime::Kernel& EpilogueKernels::get(runtime::Runtime& rt, const KernelConfig& config,
                                            Activation act, KernelDefines layer,
                                            bool residual) const {
  runtime::Kernel& k = kernels_[residual ? 1 : 0];
  if (!k) {
    layer.set("ACT", static_cast<long>(act)).set("HAS_RESIDUAL", residual ? 1 : 0);
    k = rt.kernel(family_, name_, config, layer);
  }
  return k;
}

std::vector<float> biasOrZeros(const std::vector<float>& bias, int channels, int cb) {
  if (bias.empty()) return std::vector<float>(static_cast<std::size_t>(ceilDiv(channels, cb)) * cb);
  return padChannels(bias, channels, cb);
}

int tileWidth(const KernelConfig& config, int cpu_width) {
  // GPU-class: one or two pixels per work-item, so a layer has enough work-items to fill
  // the device; CPU-class: the op's measured register tile.
  return config.tiles == TileClass::kGpu ? std::min(cpu_width, 2) : cpu_width;
}

void requireEpilogueArgs(const std::string& op, const DeviceTensor& in, int cin, const Shape& own,
                         const DeviceTensor& out, const Epilogue& epi, const KernelConfig& config) {
  requireTensor(in, op, "input", {cin, in.shape().h, in.shape().w}, config);
  requireOutput(out, epi, own, op, config, {&in, epi.residual});
}

int convOutSize(int in, int k, int stride) {
  return (in + 2 * (k / 2) - k) / stride + 1;
}

std::vector<float> padChannels(const std::vector<float>& v, int channels, int cb) {
  if (v.empty()) return v;
  std::vector<float> out(static_cast<std::size_t>(ceilDiv(channels, cb)) * cb, 0.0f);
  std::copy(v.begin(), v.end(), out.begin());
  return out;
}

runtime::Range localSize3d(std::size_t /*x*/, std::size_t /*y*/) {
  // CPU-class: fixed, not fitted to the shape: PoCL compiles a kernel again for every new
  // local size, and the idle work-items of a partial group return at once. GPU-class
  // launches get theirs from the device (runtime/launch_size.h).
  return runtime::Range(4, 4, 1);
}

}  // namespace banet::ops
