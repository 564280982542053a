// Fusion of the two aggregation branches by the attention map, softmax over the D
// disparity channels and soft-argmax regression, with an optional confidence map.
// Kernel: cl_kernels/disparity_regression.cl.
#pragma once

#include <string>

#include "host/ops/op_common.h"

namespace banet::ops {

struct DisparityRegressionDesc {
  int disparities = 0;  // D, the channels of both aggregation outputs (BANet-3D: one-channel
                        // volumes, which host/tensor/volume.h holds as D×H×W tensors)
};

class DisparityRegression {
 public:
  DisparityRegression(runtime::Runtime& rt, const DisparityRegressionDesc& desc,
                      const KernelConfig& config);

  const DisparityRegressionDesc& desc() const { return desc_; }
  Shape outputShape(const Shape& in) const;
  // Enqueues, per pixel, C = A⊙agg0 + (1−A)⊙agg1, P = softmax_d(C), disparity = Σ d·P[d]
  // and, when `confidence` is non-null, confidence = Σ P[d] over |d − disparity| ≤ 1; does
  // not wait. agg0 and agg1 are D×H×W; attention, disparity and confidence are 1×H×W.
  void enqueue(const DeviceTensor& agg0, const DeviceTensor& agg1, const DeviceTensor& attention,
               DeviceTensor& disparity, DeviceTensor* confidence = nullptr,
               const std::string& label = "disparity_regression") const;

 private:
  runtime::Runtime& rt_;
  DisparityRegressionDesc desc_;
  KernelConfig config_;
  runtime::Kernel buildKernel(bool with_confidence) const;

  runtime::Kernel kernel_;                   // disparity only
  mutable runtime::Kernel with_confidence_;  // disparity and confidence, built on first use
};

}  // namespace banet::ops
