// Dense 3×3 stride-1 convolution (zero padding 1) by Winograd F(2×2, 3×3) or F(4×4, 3×3),
// with conv2d's fused bias / residual / activation epilogue: 2.25× (4×) fewer multiply-adds
// than the direct kernel. Kernel: cl_kernels/conv2d_winograd.cl. ops::Conv2d chooses it
// (conv2d.cpp, useWinograd). fp32 only: with fp16 storage the transformed weights U = G g Gᵀ are
// rounded to half, an error the (half) weights of the direct kernel do not have (measured 5.3e-3 on
// 16 input channels where the direct kernel's bound is 3.9e-4).
#pragma once

#include <optional>
#include <vector>

#include "host/ops/activation.h"
#include "host/ops/op_common.h"

namespace banet::ops {

// A work-item's share (cl_kernels/conv2d_winograd.cl): OB output blocks × TT adjacent
// size×size tiles, NP of the transform positions ((size + 2)², 16 or 36) at a time.
struct WinogradTile {
  int output_blocks = 1;
  int tiles = 1;
  int positions = 4;
  int size = 2;  // WM, the output tile side: F(2×2, 3×3) or F(4×4, 3×3)
};
// The tile for `cout` output channels in a resolved config, as measured (the .cpp says where).
WinogradTile winogradTile(int cout, const KernelConfig& resolved);

class Conv2dWinograd {
 public:
  // weight: PyTorch layout [cout][cin][3][3]; bias: [cout] or empty for none; `tile`: the
  // work-item tile, winogradTile's when empty (tests pin others). Throws InvalidArgument
  // for a config other than fp32, bad counts or a tile the kernel is not built for.
  Conv2dWinograd(runtime::Runtime& rt, int cin, int cout, Activation act,
                 const std::vector<float>& weight, const std::vector<float>& bias,
                 const KernelConfig& config, std::optional<WinogradTile> tile = std::nullopt);

  const WinogradTile& tile() const { return tile_; }

  // Enqueues out[offset..] = act(conv3x3(in) + bias + residual) for an input of cin
  // channels; checks the arguments as Conv2d::enqueue does. Does not wait.
  void enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
               const std::string& label) const;

 private:
  const runtime::Kernel& kernel(bool residual) const;

  runtime::Runtime& rt_;
  int cin_;
  int cout_;
  Activation act_;
  KernelConfig config_;
  WinogradTile tile_;
  EpilogueKernels kernels_{"conv2d_winograd", "conv2d_winograd"};
  runtime::Buffer weight_;
  runtime::Buffer bias_;
};

// [cout][cin][3][3] -> U = G g Gᵀ ((size + 2)² per channel pair, computed in double), packed
// as cl_kernels/conv2d_winograd.cl reads it with `ob` output blocks per work-item:
// [groups][positions (ξ·(size + 2) + ν)][cin_pad][ob][cb], zero padded (exposed for tests).
std::vector<float> packWinogradWeight(const std::vector<float>& w, int cout, int cin, int cb,
                                      int ob, int size = 2);

// True where the config can run the kernel: fp32 storage and arithmetic.
bool winogradSupports(const KernelConfig& config);

}  // namespace banet::ops
