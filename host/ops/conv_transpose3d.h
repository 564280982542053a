// Transposed 3-D convolution (PyTorch ConvTranspose3d, groups 1), kernel 4, stride 2,
// padding 1 in depth, height and width: exactly twice the input in each. Fused bias /
// residual / activation epilogue, output at a channel offset: BANet-3D's hourglass
// up-sampling (upconv1..3). Kernel: cl_kernels/conv_transpose2d.cl with SLICES 1; the
// test: tests/ops/test_conv_transpose3d.cpp. A one-channel output (upconv3) is written with
// its depth in the channel lanes (OUT_DEPTH_LANES, host/tensor/volume.h), whole, so at
// channel offset 0 only; a one-channel input is not supported (BANet-3D has none).
#pragma once

#include <string>
#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"
#include "host/tensor/volume.h"

namespace banet::ops {

struct ConvTranspose3dDesc {
  int cin = 0;
  int cout = 0;
  Activation act = Activation::kNone;  // kernel 4, stride 2, padding 1
};

class ConvTranspose3d {
 public:
  // weight: PyTorch layout [cin][cout][4][4][4]; bias: [cout] or empty for none (a folded
  // BatchNorm3d becomes one).
  ConvTranspose3d(runtime::Runtime& rt, const ConvTranspose3dDesc& desc,
                  const std::vector<float>& weight, const std::vector<float>& bias,
                  const KernelConfig& config);

  const ConvTranspose3dDesc& desc() const { return desc_; }
  VolumeShape outputShape(const VolumeShape& in) const;  // {cout, 2·d, 2·h, 2·w}
  // Enqueues out[offset..] = act(convT(in) + bias + residual); does not wait. `in` holds a
  // volume of `in_shape`, `out` one of outputShape(in_shape) at epi.channel_offset.
  void enqueue(const DeviceTensor& in, const VolumeShape& in_shape, DeviceTensor& out,
               const Epilogue& epi = {}, const std::string& label = "conv_transpose3d") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;
  bool depthLanes() const { return desc_.cout == 1; }  // the output's depth in the lanes

  runtime::Runtime& rt_;
  ConvTranspose3dDesc desc_;
  KernelConfig config_;
  int tile_width_;
  EpilogueKernels kernels_{"conv_transpose2d", "conv_transpose2d"};
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

}  // namespace banet::ops
