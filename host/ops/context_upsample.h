// Context upsampling ×4 of the 1/4-resolution disparity: a softmax over 9 weight logits per
// full-resolution pixel mixes the 3×3 coarse neighbourhood, times 4 (BANet's spx output).
// Kernel: cl_kernels/context_upsample.cl.
#pragma once

#include <string>

#include "host/ops/op_common.h"

namespace banet::ops {

class ContextUpsample {
 public:
  static constexpr int kFactor = 4;  // FACTOR in cl_kernels/context_upsample.cl
  static constexpr int kTaps = 9;    // 3×3 neighbourhood, the logits' channels

  // `narrow_output`: the output is a narrow tensor (host/runtime/kernel_config.h,
  // narrowLayout), as the network's full-resolution disparity.
  ContextUpsample(runtime::Runtime& rt, const KernelConfig& config, bool narrow_output = false);

  // 1×(4h)×(4w) for a coarse disparity of 1×h×w.
  Shape outputShape(const Shape& disparity) const;
  // Enqueues out(y, x) = 4·Σ_k softmax_k(logits)(y, x)·d0(y/4 + k/3 − 1, x/4 + k%3 − 1), d0 = 0
  // outside its map; does not wait. disparity is 1×h×w, logits 9×4h×4w, out 1×4h×4w.
  void enqueue(const DeviceTensor& disparity, const DeviceTensor& logits, DeviceTensor& out,
               const std::string& label = "context_upsample") const;

 private:
  runtime::Runtime& rt_;
  KernelConfig config_;
  KernelConfig out_layout_;
  runtime::Kernel kernel_;
};

}  // namespace banet::ops
