// Bilateral split of a cost volume by a 1-channel attention map A, broadcast over the
// channels: detail = A ⊙ cv, smooth = (1 − A) ⊙ cv. Kernel: cl_kernels/bilateral_split.cl.
#pragma once

#include <string>

#include "host/ops/op_common.h"
#include "host/tensor/volume.h"

namespace banet::ops {

struct BilateralSplitDesc {
  int channels = 0;  // C of the cost volume (and of both outputs)
};

class BilateralSplit {
 public:
  BilateralSplit(runtime::Runtime& rt, const BilateralSplitDesc& desc, const KernelConfig& config);

  const BilateralSplitDesc& desc() const { return desc_; }
  // Enqueues both outputs from one pass; does not wait. cv, detail and smooth are C×H×W,
  // attention is 1×H×W; the outputs must be distinct from each other and the inputs.
  void enqueue(const DeviceTensor& cv, const DeviceTensor& attention, DeviceTensor& detail,
               DeviceTensor& smooth, const std::string& label = "bilateral_split") const;
  // The same for a volume (BANet-3D): cv, detail and smooth hold volumes of `shape`
  // (C×D×H×W), attention is 1×H×W and scales every depth slice alike.
  void enqueue(const DeviceTensor& cv, const VolumeShape& shape, const DeviceTensor& attention,
               DeviceTensor& detail, DeviceTensor& smooth,
               const std::string& label = "bilateral_split") const;

 private:
  void launch(const DeviceTensor& cv, const Shape& own, int slice_rows,
              const DeviceTensor& attention, DeviceTensor& detail, DeviceTensor& smooth,
              const std::string& label) const;

  runtime::Runtime& rt_;
  BilateralSplitDesc desc_;
  KernelConfig config_;
  runtime::Kernel kernel_;
};

}  // namespace banet::ops
