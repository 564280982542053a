// Transposed convolution (PyTorch ConvTranspose2d, groups 1) with stride 2 and padding 1, in
// the two forms BANet uses: k3 with output_padding 1 (BasicDeconv) and k4 (spx.0, BANet-3D);
// both give exactly twice the input size. Fused bias / residual / activation epilogue.
// Kernel: cl_kernels/conv_transpose2d.cl.
#pragma once

#include <string>
#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"

namespace banet::ops {

struct ConvTranspose2dDesc {
  int cin = 0;
  int cout = 0;
  int ksize = 3;  // 3 (output_padding 1) or 4 (output_padding 0); stride 2, padding 1
  Activation act = Activation::kNone;
};

class ConvTranspose2d {
 public:
  // weight: PyTorch layout [cin][cout][k][k]; bias: [cout] or empty for none (a folded
  // BatchNorm becomes one).
  ConvTranspose2d(runtime::Runtime& rt, const ConvTranspose2dDesc& desc,
                  const std::vector<float>& weight, const std::vector<float>& bias,
                  const KernelConfig& config);

  const ConvTranspose2dDesc& desc() const { return desc_; }
  Shape outputShape(const Shape& in) const;  // {cout, 2·h, 2·w}
  // Enqueues out[offset..] = act(convT(in) + bias + residual); does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "conv_transpose2d") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  ConvTranspose2dDesc desc_;
  KernelConfig config_;
  int tile_width_;
  EpilogueKernels kernels_{"conv_transpose2d", "conv_transpose2d"};
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

// [cin][cout][k][k] -> [cout/cb][k][k][cin_pad][cb], zero padded (exposed for tests).
std::vector<float> packConvTransposeWeight(const std::vector<float>& w, int cin, int cout, int k,
                                           int cb);
// [cin][cout][taps] -> [cout/cb][taps][cin_pad][cb] (ConvTranspose3d: taps k³).
std::vector<float> packTransposedTapWeights(const std::vector<float>& w, int cin, int cout,
                                            int taps, int cb);

}  // namespace banet::ops
