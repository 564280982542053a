// Depthwise 3×3 convolution (groups = channels; stride 1 or 2; zero padding 1) with a fused
// bias / residual / activation epilogue. Kernel: cl_kernels/depthwise_conv.cl.
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"

namespace banet::ops {

struct DepthwiseConvDesc {
  int channels = 0;
  int stride = 1;
  Activation act = Activation::kNone;
};

class DepthwiseConv3x3 {
 public:
  // weight: PyTorch layout [channels][1][3][3]; bias: [channels] or empty for none.
  // tile_width: output pixels per work-item (TW, 1..16); 0 takes kDefaultTileWidth.
  DepthwiseConv3x3(runtime::Runtime& rt, const DepthwiseConvDesc& desc,
                   const std::vector<float>& weight, const std::vector<float>& bias,
                   const KernelConfig& config, int tile_width = 0);

  static constexpr int kDefaultTileWidth = 4;  // measured with bench_pointwise
  const DepthwiseConvDesc& desc() const { return desc_; }
  int tileWidth() const { return tile_width_; }
  Shape outputShape(const Shape& in) const;
  // Enqueues out[offset..] = act(dwconv(in) + bias + residual); does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "depthwise_conv3x3") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  DepthwiseConvDesc desc_;
  KernelConfig config_;
  int tile_width_;
  EpilogueKernels kernels_{"depthwise_conv", "depthwise_conv3x3"};
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

// [channels][1][3][3] -> [channels/cb][3][3][cb], zero padded (exposed for tests).
std::vector<float> packDepthwiseWeight(const std::vector<float>& w, int channels, int cb);

}  // namespace banet::ops
