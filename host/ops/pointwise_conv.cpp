#include "host/ops/pointwise_conv.h"

namespace banet::ops {
namespace {
constexpr std::size_t kLocalTiles = 16;  // work-items per work-group along the pixels
}

PointwiseTile defaultPointwiseTile(const KernelConfig& resolved, cl_uint native_float_width,
                                   int cout) {
  if (resolved.tiles == TileClass::kGpu) return {2, 1};
  const int cb = resolved.cb;
  // Measured with bench_pointwise (PoCL, cb 16; docs/performance.md section 12). AVX-512
  // (native width 16): a float16 fills one of 32 registers, so 4 x 1 keeps only 4
  // multiply-add chains in flight, too few for the FMA latency; on a Zen 5 at 96x128, 6 x 2
  // (12 accumulators) ran at 225-290 GFLOP/s where 4 x 1 ran at 124-190. It needs the
  // kernel's one-pointer whole tiles, or the pixels' pointers spill. An odd block count
  // (4 of BANet-2D's 141 pointwise launches) takes 8 x 1, slower than 6 x 2 on the even
  // shapes measured but with no block computed in vain.
  if (cb >= 16 && native_float_width >= 16) {
    if (ceilDiv(cout, cb) % 2 == 0) return {6, 2};
    return {8, 1};
  }
  // AVX2: cb 4/8: 4 pixels x 2 blocks, 8 accumulators + 2 weights + 1 broadcast of 16 ymm
  // registers; 2x4 is as fast but wastes more blocks when cout/cb is not a multiple of 4.
  // cb 16: a float16 takes two registers, so 4 x 1 (2x2, 5x1 and 6x1 measure the same or
  // slower).
  if (cb >= 16) return {4, 1};
  return {4, 2};
}

std::vector<float> packPointwiseWeight(const std::vector<float>& w, int cout, int cin, int cb,
                                       int ob) {
  const int cin_pad = ceilDiv(cin, cb) * cb;
  const int groups = ceilDiv(ceilDiv(cout, cb), ob);
  std::vector<float> out(static_cast<std::size_t>(groups) * cin_pad * ob * cb, 0.0f);
  for (int oc = 0; oc < cout; ++oc) {
    const int block = oc / cb;
    for (int ic = 0; ic < cin; ++ic) {
      const std::size_t dst =
          ((static_cast<std::size_t>(block / ob) * cin_pad + ic) * ob + block % ob) * cb + oc % cb;
      out[dst] = w[static_cast<std::size_t>(oc) * cin + ic];
    }
  }
  return out;
}

PointwiseConv::PointwiseConv(runtime::Runtime& rt, const PointwiseConvDesc& desc,
                             const std::vector<float>& weight, const std::vector<float>& bias,
                             const KernelConfig& config, PointwiseTile tile)
    : rt_(rt), desc_(desc), config_(config), tile_(tile) {
  const std::string op = "pointwise_conv";
  require(desc.cin > 0 && desc.cout > 0, op, "channel counts must be positive");
  if (tile_.width == 0 && tile_.out_blocks == 0)
    tile_ = defaultPointwiseTile(rt.resolve(config), rt.device().native_float_width, desc.cout);
  require(tile_.width >= 1 && tile_.width <= 16 && tile_.out_blocks >= 1 && tile_.out_blocks <= 4,
          op,
          "tile must be 1..16 pixels x 1..4 blocks, got " + std::to_string(tile_.width) + "x" +
              std::to_string(tile_.out_blocks));
  const std::size_t expected = static_cast<std::size_t>(desc.cout) * desc.cin;
  requireWeightCount(op, weight.size(), expected, "cout x cin x 1 x 1");
  requireBiasCount(op, bias.size(), desc.cout);
  const std::size_t cin_pad = static_cast<std::size_t>(ceilDiv(desc.cin, config.cb)) * config.cb;
  weight_ = uploadWeights(  // rows: a group's weights, cin_pad x OB blocks
      rt, packPointwiseWeight(weight, desc.cout, desc.cin, config.cb, tile_.out_blocks),
      cin_pad * static_cast<std::size_t>(tile_.out_blocks), config);
  bias_ = uploadValues(rt, biasOrZeros(bias, desc.cout, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& PointwiseConv::kernel(bool residual) const {
  return kernels_.get(rt_, config_, desc_.act, {{"TW", tile_.width}, {"OB", tile_.out_blocks}},
                      residual);
}

void PointwiseConv::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                            const std::string& label) const {
  const std::string op = "pointwise_conv";
  const Shape own = outputShape(in.shape());
  requireEpilogueArgs(op, in, desc_.cin, own, out, epi, config_);
  const int hw = own.h * own.w;
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), in.shape().c, weight_, bias_, residualArg(epi, in), out.arg(),
            epi.channel_offset, desc_.cout);
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(hw, tile_.width));
  const std::size_t groups =
      static_cast<std::size_t>(ceilDiv(ceilDiv(desc_.cout, config_.cb), tile_.out_blocks));
  // Work-items of a work-group share their weights (kept in cache) and walk neighbouring
  // pixels. A fixed local size: PoCL compiles once per (kernel, local size), not per shape.
  rt_.launch(k, runtime::Range(tiles, groups), runtime::Range(kLocalTiles, 1), label);
}

}  // namespace banet::ops
