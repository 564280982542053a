// Dense k×k×k convolution of a volume (k = 1 or 3; stride 1 or 2 in every dimension; zero
// padding k/2) with the conv2d epilogue (bias, residual, activation, channel offset): the
// 3-D convs of BANet-3D's hourglasses. Kernel: cl_kernels/conv2d.cl, with taps in depth
// (KSIZE_D) and slices (SLICES); the test: tests/ops/test_conv3d.cpp. A one-channel input
// volume (BANet-3D's corr_stem) is read with its depth in the channel lanes (IN_DEPTH_LANES,
// host/tensor/volume.h); a one-channel output is not supported (BANet-3D's only one comes
// from ConvTranspose3d).
#pragma once

#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"
#include "host/tensor/volume.h"

namespace banet::ops {

struct Conv3dDesc {
  int cin = 0;
  int cout = 0;
  int ksize = 3;
  int stride = 1;
  Activation act = Activation::kNone;
};

class Conv3d {
 public:
  // weight: PyTorch layout [cout][cin][k][k][k]; bias: [cout] or empty for none.
  Conv3d(runtime::Runtime& rt, const Conv3dDesc& desc, const std::vector<float>& weight,
         const std::vector<float>& bias, const KernelConfig& config);

  const Conv3dDesc& desc() const { return desc_; }
  VolumeShape outputShape(const VolumeShape& in) const;
  // Enqueues out[offset..] = act(conv(in) + bias + residual); does not wait. `in` holds a
  // volume of `in_shape` (a tensor of in_shape.planes()); `out` one of outputShape(in_shape)
  // with the op's channels at epi.channel_offset, the residual one of the op's own shape.
  void enqueue(const DeviceTensor& in, const VolumeShape& in_shape, DeviceTensor& out,
               const Epilogue& epi = {}, const std::string& label = "conv3d") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  Conv3dDesc desc_;
  KernelConfig config_;
  int tile_width_;
  EpilogueKernels kernels_{"conv2d", "conv2d"};
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

}  // namespace banet::ops
