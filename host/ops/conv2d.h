// Dense k×k convolution (k = 1, 3, 5; stride 1 or 2; zero padding k/2) with a fused
// bias / residual / activation epilogue. Kernel: cl_kernels/conv2d.cl, or for 3×3 stride 1
// where the config chooses it (useWinograd), cl_kernels/conv2d_winograd.cl.
#pragma once

#include <memory>
#include <vector>

#include "host/ops/activation.h"
#include "host/ops/conv2d_winograd.h"
#include "host/ops/op_common.h"

namespace banet::ops {

struct Conv2dDesc {
  int cin = 0;
  int cout = 0;
  int ksize = 3;
  int stride = 1;
  Activation act = Activation::kNone;
  // The input is a narrow tensor (at most kNarrowBlock channels in blocks of that many
  // lanes: host/runtime/kernel_config.h, narrowLayout), as the stems read the images.
  bool narrow_input = false;
};

class Conv2d {
 public:
  // weight: PyTorch layout [cout][cin][k][k]; bias: [cout] or empty for none.
  Conv2d(runtime::Runtime& rt, const Conv2dDesc& desc, const std::vector<float>& weight,
         const std::vector<float>& bias, const KernelConfig& config);

  const Conv2dDesc& desc() const { return desc_; }
  bool winograd() const { return winograd_ != nullptr; }
  Shape outputShape(const Shape& in) const;
  // Enqueues out[offset..] = act(conv(in) + bias + residual); does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi = {},
               const std::string& label = "conv2d") const;

 private:
  const runtime::Kernel& kernel(bool residual) const;
  KernelConfig inputLayout() const;  // the config's, or narrow (desc.narrow_input)
  // One output channel from full blocks: conv2d_one_out, lanes over the input channels.
  bool oneOutput() const { return desc_.cout == 1 && !desc_.narrow_input; }

  runtime::Runtime& rt_;
  Conv2dDesc desc_;
  KernelConfig config_;
  int tile_width_;
  EpilogueKernels kernels_{"conv2d", "conv2d"};
  EpilogueKernels one_out_kernels_{"conv2d", "conv2d_one_out"};
  runtime::Buffer weight_;  // the direct kernel's; empty when winograd_ serves the layer
  runtime::Buffer bias_;
  std::unique_ptr<Conv2dWinograd> winograd_;
};

// Whether a conv of `desc` runs by Winograd (ops::winogradTile picks F(2×2) or F(4×4)) in `config`
// (resolved): 3×3 stride 1 from a full-block input, fp32 arithmetic; conv3x3=winograd forces it
// there, =direct never; auto takes it with CPU-class tiles and at least kWinogradMinChannels in and
// out.
bool useWinograd(const Conv2dDesc& desc, const KernelConfig& config);
constexpr int kWinogradMinChannels = 16;

// [cout][cin][taps] -> [cout/cb][taps][cin_pad][cb], zero padded: rows (output block, tap)
// of cin_pad blocks, the taps in PyTorch's order (ky, kx; or kd, ky, kx for conv3d).
std::vector<float> packTapWeights(const std::vector<float>& w, int cout, int cin, int taps, int cb);
// A dense conv's weight as its kernel reads it, packed (packTapWeights) and uploaded as rows
// (output block, tap) of cin_pad blocks; `w` is [cout][cin][taps], or [cin][cout][taps] for
// a transposed conv (PyTorch's orders).
runtime::Buffer uploadTapWeights(runtime::Runtime& rt, const std::vector<float>& w, int cout,
                                 int cin, int taps, bool transposed, const KernelConfig& config);
// [1][cin][k][k] -> [k][k][cin_pad], zero padded: conv2d_one_out's rows (taps) of input
// channel blocks (exposed for tests).
std::vector<float> packOneOutputWeight(const std::vector<float>& w, int cin, int k, int cb);
// [cout][cin][k][k] -> [cout/cb][k][k][cin_pad][cb], zero padded (exposed for tests).
std::vector<float> packConvWeight(const std::vector<float>& w, int cout, int cin, int k, int cb);

}  // namespace banet::ops
