// Bilinear resize to a fixed output size with PyTorch F.interpolate(mode='bilinear',
// align_corners=False) semantics (half-pixel centres, edges clamped), up or down, any channel
// count; optional residual add and output at a channel offset (cat(conv0, up(conv1), ...)
// without a copy). Kernel: cl_kernels/resize_bilinear.cl.
#pragma once

#include <string>

#include "host/ops/op_common.h"

namespace banet::ops {

struct ResizeBilinearDesc {
  int out_h = 0;
  int out_w = 0;
  // The output is a narrow tensor (at most kNarrowBlock channels in blocks of that many
  // lanes, host/runtime/kernel_config.h: narrowLayout), written whole at offset 0 without
  // a residual: the network's full-resolution confidence and attention maps.
  bool narrow_output = false;
};

class ResizeBilinear {
 public:
  ResizeBilinear(runtime::Runtime& rt, const ResizeBilinearDesc& desc, const KernelConfig& config);

  const ResizeBilinearDesc& desc() const { return desc_; }
  Shape outputShape(const Shape& in) const;  // {in.c, out_h, out_w}
  // Enqueues out[offset..] = resize(in) + residual; does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "resize_bilinear") const;

 private:
  runtime::Runtime& rt_;
  ResizeBilinearDesc desc_;
  KernelConfig config_;
  KernelConfig out_layout_;  // the config's, or narrow (desc.narrow_output)
  runtime::Kernel kernel_;   // without residual
  runtime::Kernel with_residual_;
};

}  // namespace banet::ops
