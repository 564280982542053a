#include "host/ops/conv2d_winograd.h"

#include <array>

namespace banet::ops {
namespace {
// G of F(2×2, 3×3) and of F(4×4, 3×3) (points 0, ±1, ±2): U = G g Gᵀ.
constexpr double kG2[4][3] = {{1, 0, 0}, {0.5, 0.5, 0.5}, {0.5, -0.5, 0.5}, {0, 0, 1}};
constexpr double kG4[6][3] = {{1.0 / 4, 0, 0},
                              {-1.0 / 6, -1.0 / 6, -1.0 / 6},
                              {-1.0 / 6, 1.0 / 6, -1.0 / 6},
                              {1.0 / 24, 1.0 / 12, 1.0 / 6},
                              {1.0 / 24, -1.0 / 12, 1.0 / 6},
                              {0, 0, 1}};

double gOf(int size, int row, int col) {
  return size == 4 ? kG4[row][col] : kG2[row][col];
}

bool positionsFit(const WinogradTile& t) {
  if (t.size == 2) return t.positions == 1 || t.positions == 2 || t.positions == 4;
  return t.size == 4 && t.positions >= 1 && t.positions <= 6 && 36 % t.positions == 0;
}
}  // namespace

std::vector<float> packWinogradWeight(const std::vector<float>& w, int cout, int cin, int cb,
                                      int ob, int size) {
  require(size == 2 || size == 4, "conv2d (Winograd)",
          "output tile side must be 2 or 4, got " + std::to_string(size));
  const int side = size + 2, positions = side * side;
  const int cin_pad = ceilDiv(cin, cb) * cb;
  const int groups = ceilDiv(ceilDiv(cout, cb), ob);
  std::vector<float> out(static_cast<std::size_t>(groups) * positions * cin_pad * ob * cb, 0.0f);
  for (int oc = 0; oc < cout; ++oc)
    for (int ic = 0; ic < cin; ++ic) {
      const float* g = &w[(static_cast<std::size_t>(oc) * cin + ic) * 9];
      std::array<std::array<double, 3>, 6> gg{};  // G g
      for (int i = 0; i < side; ++i)
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < 3; ++j) gg[i][k] += gOf(size, i, j) * g[j * 3 + k];
      for (int xi = 0; xi < side; ++xi)
        for (int nu = 0; nu < side; ++nu) {
          double u = 0;  // (G g Gᵀ)[xi][nu]
          for (int k = 0; k < 3; ++k) u += gg[xi][k] * gOf(size, nu, k);
          const int block = oc / cb;
          const std::size_t dst =
              (((static_cast<std::size_t>(block / ob) * positions + xi * side + nu) * cin_pad +
                ic) *
                   ob +
               block % ob) *
                  cb +
              oc % cb;
          out[dst] = static_cast<float>(u);
        }
    }
  return out;
}

WinogradTile winogradTile(int cout, const KernelConfig& resolved) {
  // Measured per layer on PoCL (2-core AMD EPYC, AVX2; bench_pointwise --ops wino and
  // BANet-2D at 960x544, docs/performance.md sections 10 and 12). GPU-class: one tile and
  // block per work-item, so a layer has many work-items.
  if (resolved.tiles == TileClass::kGpu) return {1, 1, 4};
  const bool even_blocks = ceilDiv(cout, resolved.cb) % 2 == 0;
  // cb 16: F(4×4) at 1.2–1.7× F(2×2)'s rate from 17×30 to 136×240 pixels, 2 blocks × 2
  // tiles a position at a time on an even number of blocks, 1 block × 3 tiles × 2
  // positions on an odd one (no wasted block).
  if (resolved.cb >= 16) return even_blocks ? WinogradTile{2, 2, 1, 4} : WinogradTile{1, 3, 2, 4};
  // Narrower blocks, F(2×2): 2 blocks × 2 tiles a position at a time is 1.2–1.3× faster than
  // 1 × 1 with 4 positions a pass on an even number of blocks; on an odd number the second
  // block of the last group is wasted work, and 1 × 1 × 4 is faster.
  if (even_blocks) return {2, 2, 1};
  return {1, 1, 4};
}

bool winogradSupports(const KernelConfig& config) {
  return config.precision == Precision::kF32;
}

Conv2dWinograd::Conv2dWinograd(runtime::Runtime& rt, int cin, int cout, Activation act,
                               const std::vector<float>& weight, const std::vector<float>& bias,
                               const KernelConfig& config, std::optional<WinogradTile> tile)
    : rt_(rt),
      cin_(cin),
      cout_(cout),
      act_(act),
      config_(config),
      tile_(tile ? *tile : winogradTile(cout, rt.resolve(config))) {
  const std::string op = "conv2d (Winograd)";
  require(winogradSupports(config), op, "needs fp32, got config " + config.name());
  require(tile_.output_blocks >= 1 && tile_.output_blocks <= 4 && tile_.tiles >= 1 &&
              tile_.tiles <= 4 && positionsFit(tile_),
          op,
          "tile must be 1-4 blocks x 1-4 tiles of side 2 (1, 2 or 4 positions at a time) or 4 "
          "(1, 2, 3, 4 or 6)");
  requireWeightCount(op, weight.size(), static_cast<std::size_t>(cout) * cin * 9,
                     "cout x cin x 3 x 3");
  requireBiasCount(op, bias.size(), cout);
  const std::size_t row_blocks =
      static_cast<std::size_t>(ceilDiv(cin, config.cb)) * config.cb * tile_.output_blocks;
  weight_ = uploadWeights(
      rt, packWinogradWeight(weight, cout, cin, config.cb, tile_.output_blocks, tile_.size),
      row_blocks, config);
  bias_ = uploadValues(rt, biasOrZeros(bias, cout, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& Conv2dWinograd::kernel(bool residual) const {
  return kernels_.get(rt_, config_, act_,
                      {{"NP", tile_.positions},
                       {"OB", tile_.output_blocks},
                       {"TT", tile_.tiles},
                       {"WM", tile_.size}},
                      residual);
}

void Conv2dWinograd::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                             const std::string& label) const {
  requireEpilogueArgs("conv2d (Winograd)", in, cin_, {cout_, in.shape().h, in.shape().w}, out, epi,
                      config_);
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), in.shape().c, weight_, bias_, residualArg(epi, in), out.arg(),
            epi.channel_offset, cout_);
  const std::size_t tiles_w = static_cast<std::size_t>(ceilDiv(in.shape().w, tile_.size));
  const std::size_t items_w =
      static_cast<std::size_t>(ceilDiv(static_cast<int>(tiles_w), tile_.tiles));
  const std::size_t tiles_h = static_cast<std::size_t>(ceilDiv(in.shape().h, tile_.size));
  rt_.launch(k,
             runtime::Range(items_w, tiles_h,
                            static_cast<std::size_t>(
                                ceilDiv(ceilDiv(cout_, config_.cb), tile_.output_blocks))),
             localSize3d(items_w, tiles_h), label);
}

}  // namespace banet::ops
