// What the operator classes share: output placement, argument checks, weight packing.
#pragma once

#include <string>
#include <vector>

#include "host/ops/activation.h"
#include "host/runtime/runtime.h"
#include "host/tensor/tensor.h"
#include "host/tensor/volume.h"

namespace banet::ops {

// Where a conv-like op writes and what it adds before its activation:
// out[channel_offset + c] = act(conv(in)[c] + bias[c] + residual[c]).
struct Epilogue {
  const DeviceTensor* residual = nullptr;  // same shape as the op's own output, or null
  int channel_offset = 0;                  // first channel of the op's output in `out`
};

// Throws InvalidArgument("<op>: <what>") unless `ok`.
void require(bool ok, const std::string& op, const std::string& what);

// Checks a tensor argument is allocated, in the op's layout/precision and of `expected` shape.
void requireTensor(const DeviceTensor& t, const std::string& op, const std::string& role,
                   const Shape& expected, const KernelConfig& config);

// Checks `out` can hold `own` channels at `epi.channel_offset` with own's H×W, that the
// residual (if any) has shape `own`, and that `out` aliases none of `inputs`.
void requireOutput(const DeviceTensor& out, const Epilogue& epi, const Shape& own,
                   const std::string& op, const KernelConfig& config,
                   std::initializer_list<const DeviceTensor*> inputs);

// Checks `shape` has `channels` channels and positive dimensions and that `t` holds a volume
// of it (a tensor of shape.planes(), host/tensor/volume.h) in the op's layout.
void requireVolume(const DeviceTensor& t, const std::string& op, const std::string& role,
                   const VolumeShape& shape, int channels, const KernelConfig& config);

// The checks of every op with an Epilogue: `in` is allocated, in the op's layout, with
// `cin` channels (any H×W), and `out`/`epi` can take the op's output of shape `own`.
void requireEpilogueArgs(const std::string& op, const DeviceTensor& in, int cin, const Shape& own,
                         const DeviceTensor& out, const Epilogue& epi, const KernelConfig& config);

// Checks a weight tensor has `expected` values ("weight has N values, expected M (layout)")
// and that a bias is empty or has `channels` values.
void requireWeightCount(const std::string& op, std::size_t got, std::size_t expected,
                        const std::string& layout);
void requireBiasCount(const std::string& op, std::size_t got, int channels);

// The residual as a kernel argument. Without one the kernel is built with HAS_RESIDUAL=0
// and never reads it, but an image argument cannot be NULL, so `in` stands in.
runtime::TensorArg residualArg(const Epilogue& epi, const DeviceTensor& in);

// The two builds of a conv-like op's kernel, without and with a residual: each made on
// first use from the layer's own macros (`layer`) plus ACT and HAS_RESIDUAL, so a layer
// that never adds a residual never compiles that variant.
class EpilogueKernels {
 public:
  EpilogueKernels(const char* family, const char* name) : family_(family), name_(name) {}
  const runtime::Kernel& get(runtime::Runtime& rt, const KernelConfig& config, Activation act,
                             KernelDefines layer, bool residual) const;

 private:
  const char* family_;
  const char* name_;
  mutable runtime::Kernel kernels_[2];
};

// A bias padded to whole blocks, or zeros when there is none (kernels always add one).
std::vector<float> biasOrZeros(const std::vector<float>& bias, int channels, int cb);

// Output pixels per work-item: `cpu_width` for CPU-class tiles, at most 2 for GPU-class.
int tileWidth(const KernelConfig& config, int cpu_width);

// Output size of a k×k window with stride s and zero padding k/2 (PyTorch's formula).
int convOutSize(int in, int k, int stride);

// Pads a per-channel vector to whole blocks with zeros (empty stays empty).
std::vector<float> padChannels(const std::vector<float>& v, int channels, int cb);

// CPU-class work-group for a 3-D launch whose dims are (x tiles, rows, blocks): small
// groups, because each work-item already runs a long reduction.
runtime::Range localSize3d(std::size_t x, std::size_t y);

}  // namespace banet::ops
