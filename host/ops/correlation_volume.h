// Correlation volume of left and right features over D disparities, a weighted channel sum
// of shifted products (BANet's build_cv). Kernel: cl_kernels/correlation_volume.cl.
#pragma once

#include <string>
#include <vector>

#include "host/ops/op_common.h"

namespace banet::ops {

struct CorrelationVolumeDesc {
  int channels = 0;     // C of the left and right features
  int disparities = 0;  // D, the output channels (BANet-3D: the D slices of a one-channel
                        // volume, which host/tensor/volume.h holds as this D×H×W tensor)
};

class CorrelationVolume {
 public:
  // mean_weight: build_cv.reduce_mean.weight, [1][C][1][1] flattened to C values.
  CorrelationVolume(runtime::Runtime& rt, const CorrelationVolumeDesc& desc,
                    const std::vector<float>& mean_weight, const KernelConfig& config);

  const CorrelationVolumeDesc& desc() const { return desc_; }
  Shape outputShape(const Shape& in) const;
  // Enqueues out[d](y, x) = Σ_c m[c]·left[c](y, x)·right[c](y, x − d) (0 for x < d); does
  // not wait. left and right must both be C×H×W; out must be D×H×W.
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
