// Correlation volume of left and right features over D disparities, a weighted channel sum
// of shifted products (BANet's build_cv). Kernel: cl_kernels/correlation_volume.cl.
#pragma once

#include <string>
#include <vector>

#include "host/ops/op_common.h"

namespace banet::ops {

struct CorrelationVolumeDesc {
  int channels = 0;     // C of the left and right features
  int disparities = 0;  // D, the output channels
  // BANet-3D: the output is a 1×D×H×W volume (host/tensor/volume.h), a tensor of
  // 1×(D·H)×W, instead of D×H×W.
  bool volume_output = false;
};

class CorrelationVolume {
 public:
  // mean_weight: build_cv.reduce_mean.weight, [1][C][1][1] flattened to C values.
  CorrelationVolume(runtime::Runtime& rt, const CorrelationVolumeDesc& desc,
                    const std::vector<float>& mean_weight, const KernelConfig& config);

  const CorrelationVolumeDesc& desc() const { return desc_; }
  Shape outputShape(const Shape& in) const;
  // Enqueues out[d](y, x) = Σ_c m[c]·left[c](y, x)·right[c](y, x − d) (0 for x < d); does
  // not wait. left and right must both be C×H×W; out must be D×H×W (volume_output:
  // 1×(D·H)×W).
  void enqueue(const DeviceTensor& left, const DeviceTensor& right, DeviceTensor& out,
               const std::string& label = "correlation_volume") const;

 private:
  runtime::Runtime& rt_;
  CorrelationVolumeDesc desc_;
  KernelConfig config_;
  runtime::Kernel kernel_;
  runtime::Buffer mean_weight_;
};

}  // namespace banet::ops
