// The depthwise 3×3 conv + activation and the 1×1 projection of an inverted-residual block in
// one launch, the depthwise output never written, with the projection's bias / residual /
// activation epilogue. Kernel: cl_kernels/depthwise_conv.cl, kernel depthwise_project. Where the
// network uses it: docs/fusion.md.
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"

namespace banet::ops {

struct DepthwiseProjectDesc {
  int hidden = 0;                         // channels of the input and of the depthwise conv
  int cout = 0;                           // of the projection
  int stride = 1;                         // of the depthwise conv: 1 or 2
  Activation dw_act = Activation::kNone;  // after the depthwise conv
  Activation act = Activation::kNone;     // after the projection
};

// Register tile of one work-item: out_blocks (OB) projection output blocks × width (TW)
// pixels of a row.
struct DepthwiseProjectTile {
  int width = 0;       // TW, 1..16
  int out_blocks = 0;  // OB, 1..8
};

// CPU-class tiles: 8 accumulator registers of 16 (AVX2), as ops::defaultPointwiseTile, with
// as many output blocks as fit, since each group of them recomputes the depthwise conv.
// GPU-class: 2 pixels × 1 block.
DepthwiseProjectTile defaultDepthwiseProjectTile(const KernelConfig& resolved);

// The work-group's local tile of depthwise outputs: 16 work-items × TW pixels × the hidden
// channels (whole blocks) in the arithmetic type.
std::size_t depthwiseProjectLocalBytes(const KernelConfig& resolved, DepthwiseProjectTile tile,
                                       int hidden);

// Whether the network runs a depthwise conv (hidden channels) and its projection (cout) fused
// on this device: its local tile must fit the device's local memory, and only with CPU-class
// tiles where the projection's outputs make one group of OB blocks. More groups each
// recompute the depthwise conv, and measured slower than the two launches (docs/fusion.md);
// GPU-class tiles are not measured yet, so they keep the two launches.
bool depthwiseProjectPays(const runtime::Runtime& rt, const KernelConfig& resolved, int hidden,
                          int cout);

class DepthwiseProject {
 public:
  // depthwise_weight: PyTorch layout [hidden][1][3][3]; project_weight: [cout][hidden][1][1];
  // biases: [hidden] / [cout] or empty for none. A tile with zero fields takes
  // defaultDepthwiseProjectTile(config).
  DepthwiseProject(runtime::Runtime& rt, const DepthwiseProjectDesc& desc,
                   const std::vector<float>& depthwise_weight,
                   const std::vector<float>& depthwise_bias,
                   const std::vector<float>& project_weight, const std::vector<float>& project_bias,
                   const KernelConfig& config, DepthwiseProjectTile tile = {});

  const DepthwiseProjectDesc& desc() const { return desc_; }
  const DepthwiseProjectTile& tile() const { return tile_; }
  Shape outputShape(const Shape& in) const;
  // Enqueues out[offset..] = act(conv1x1(dw_act(dwconv(in) + b1)) + b2 + residual);
  // does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "depthwise_project") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  DepthwiseProjectDesc desc_;
  KernelConfig config_;
  DepthwiseProjectTile tile_;
  EpilogueKernels kernels_{"depthwise_conv", "depthwise_project"};
  runtime::Buffer depthwise_weight_;
  runtime::Buffer depthwise_bias_;
  runtime::Buffer project_weight_;
  runtime::Buffer project_bias_;
};

}  // namespace banet::ops
