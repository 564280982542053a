// Pointwise 1×1 convolution (stride 1) with a fused bias / residual / activation epilogue,
// as a register-tiled matrix product over flattened pixels. Kernel: cl_kernels/pointwise_conv.cl.
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"

namespace banet::ops {

struct PointwiseConvDesc {
  int cin = 0;
  int cout = 0;
  Activation act = Activation::kNone;
};

// Register tile of one work-item: out_blocks (OB) output channel blocks × width (TW) pixels.
struct PointwiseTile {
  int width = 0;       // TW, 1..16
  int out_blocks = 0;  // OB, 1..4
};

// The tile measured fastest (see bench/bench_pointwise.cpp) on CPUs for a channel block, the
// device's CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT (its SIMD registers) and cout; GPU-class
// configs take 2 pixels × 1 block (many work-items, few registers each).
PointwiseTile defaultPointwiseTile(const KernelConfig& resolved, cl_uint native_float_width,
                                   int cout);

class PointwiseConv {
 public:
  // weight: PyTorch layout [cout][cin][1][1]; bias: [cout] or empty for none.
  // A tile with zero fields takes defaultPointwiseTile(config).
  PointwiseConv(runtime::Runtime& rt, const PointwiseConvDesc& desc,
                const std::vector<float>& weight, const std::vector<float>& bias,
                const KernelConfig& config, PointwiseTile tile = {});

  const PointwiseConvDesc& desc() const { return desc_; }
  const PointwiseTile& tile() const { return tile_; }
  Shape outputShape(const Shape& in) const { return {desc_.cout, in.h, in.w}; }
  // Enqueues out[offset..] = act(conv1x1(in) + bias + residual); does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "pointwise_conv") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  PointwiseConvDesc desc_;
  KernelConfig config_;
  PointwiseTile tile_;
  EpilogueKernels kernels_{"pointwise_conv", "pointwise_conv"};
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

// [cout][cin] -> [groups][cin_pad][ob][cb] with groups = ceil(ceil(cout/cb)/ob), zero padded
// (exposed for tests).
std::vector<float> packPointwiseWeight(const std::vector<float>& w, int cout, int cin, int cb,
                                       int ob);

}  // namespace banet::ops
