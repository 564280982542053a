// Per-pixel L2 normalisation over the channels, x / (‖x‖₂ + 1e-5): BANet-3D's matching
// features (left and right) before the correlation volume. Kernel: cl_kernels/l2_normalize.cl.
#pragma once

#include <string>

#include "host/ops/op_common.h"

namespace banet::ops {

struct L2NormalizeDesc {
  int channels = 0;  // C, over which each pixel's norm is taken
};

class L2Normalize {
 public:
  L2Normalize(runtime::Runtime& rt, const L2NormalizeDesc& desc, const KernelConfig& config);

  const L2NormalizeDesc& desc() const { return desc_; }
  // Enqueues out = in / (‖in‖ + 1e-5) per pixel; in and out are C×H×W of one shape, and
  // out may be in with buffer storage (not with images); does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out,
               const std::string& label = "l2_normalize") const;

 private:
  runtime::Runtime& rt_;
  L2NormalizeDesc desc_;
  KernelConfig config_;
  runtime::Kernel kernel_;
};

}  // namespace banet::ops
