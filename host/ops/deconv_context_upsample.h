// BANet's upsampling head in one op: the k4 stride-2 transposed conv to the 9 weight logits
// (spx.0, ops::ConvTranspose2d) fused with the context upsampling that consumes them
// (ops::ContextUpsample), so the 9-channel full-resolution logits are never stored.
// The same numbers as the two ops one after the other.
// Kernel: cl_kernels/conv_transpose2d.cl (CONTEXT_UPSAMPLE).
#pragma once

#include <string>
#include <vector>

#include "host/ops/op_common.h"

namespace banet::ops {

struct DeconvContextUpsampleDesc {
  int cin = 0;  // channels of the half-resolution features
  // The output is a narrow tensor (host/runtime/kernel_config.h, narrowLayout), as the
  // network's disparity.
  bool narrow_output = false;
};

class DeconvContextUpsample {
 public:
  static constexpr int kTaps = 9;    // logits: the 3×3 coarse neighbourhood
  static constexpr int kKernel = 4;  // the transposed conv's k (stride 2, padding 1)
  static constexpr int kFactor = 4;  // coarse disparity to output

  // weight: PyTorch ConvTranspose2d layout [cin][9][4][4]; bias: [9] or empty for none.
  DeconvContextUpsample(runtime::Runtime& rt, const DeconvContextUpsampleDesc& desc,
                        const std::vector<float>& weight, const std::vector<float>& bias,
                        const KernelConfig& config);

  // Enqueues out(y, x) = 4·Σ_k softmax_k(convT(features) + bias)(y, x)·d0(y/4 + k/3 − 1,
  // x/4 + k%3 − 1), d0 = 0 outside its map; does not wait. features: cin×(2h)×(2w),
  // disparity: 1×h×w, out: 1×(4h)×(4w).
  void enqueue(const DeviceTensor& features, const DeviceTensor& disparity, DeviceTensor& out,
               const std::string& label = "deconv_context_upsample") const;

 private:
  runtime::Runtime& rt_;
  DeconvContextUpsampleDesc desc_;
  KernelConfig config_;
  KernelConfig out_layout_;
  int tile_width_;
  runtime::Kernel kernel_;
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

}  // namespace banet::ops
