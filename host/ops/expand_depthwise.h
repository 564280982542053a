// The 1×1 expansion + activation and the depthwise 3×3 conv of an inverted-residual block in
// one launch, the expanded tensor never written (recomputed under each window instead), with
// the depthwise conv's bias / residual / activation epilogue.
// Kernel: cl_kernels/expand_depthwise.cl. Where the network uses it: docs/fusion.md.
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"

namespace banet::ops {

struct ExpandDepthwiseDesc {
  int cin = 0;
  int hidden = 0;  // channels of the expansion, and of the output
  int stride = 1;  // of the depthwise conv: 1 or 2
  Activation expand_act = Activation::kNone;
  Activation act = Activation::kNone;  // after the depthwise conv
};

class ExpandDepthwise {
 public:
  // expand_weight: PyTorch layout [hidden][cin][1][1]; depthwise_weight: [hidden][1][3][3];
  // biases: [hidden] or empty for none. tile_width: output pixels per work-item (TW, 1..16);
  // 0 takes the measured default (2 at stride 2 with 16-lane blocks, else the depthwise
  // conv's).
  ExpandDepthwise(runtime::Runtime& rt, const ExpandDepthwiseDesc& desc,
                  const std::vector<float>& expand_weight, const std::vector<float>& expand_bias,
                  const std::vector<float>& depthwise_weight,
                  const std::vector<float>& depthwise_bias, const KernelConfig& config,
                  int tile_width = 0);

  const ExpandDepthwiseDesc& desc() const { return desc_; }
  int tileWidth() const { return tile_width_; }
  Shape outputShape(const Shape& in) const;
  // Enqueues out[offset..] = act(dwconv(expand_act(conv1x1(in) + b1)) + b2 + residual);
  // does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "expand_depthwise") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  ExpandDepthwiseDesc desc_;
  KernelConfig config_;
  int tile_width_;
  EpilogueKernels kernels_{"expand_depthwise", "expand_depthwise"};
  runtime::Buffer expand_weight_;
  runtime::Buffer expand_bias_;
  runtime::Buffer depthwise_weight_;
  runtime::Buffer depthwise_bias_;
};

}  // namespace banet::ops
