#include "host/ops/expand_depthwise.h"

#include "host/ops/depthwise_conv.h"
#include "host/ops/pointwise_conv.h"

namespace banet::ops {
namespace {
constexpr std::size_t kLocalTiles = 16;  // as the depthwise conv: one row's tiles per group

// A work-item keeps SPAN = (TW - 1)·stride + 3 expansion accumulators. At stride 2 with
// 16-lane blocks, TW 4 (SPAN 9: 18 AVX2 registers) spilled; TW 2 (SPAN 5) measured 0.70x
// its time over the network's fused blocks (PoCL, 2-core AMD EPYC, 960x544; TW 3 and 1
// slower; docs/fusion.md). Otherwise the depthwise conv's width.
int expandTileWidth(const KernelConfig& resolved, int stride) {
  if (stride == 2 && resolved.cb >= 16) return ops::tileWidth(resolved, 2);
  return ops::tileWidth(resolved, DepthwiseConv3x3::kDefaultTileWidth);
}
}  // namespace

ExpandDepthwise::ExpandDepthwise(runtime::Runtime& rt, const ExpandDepthwiseDesc& desc,
                                 const std::vector<float>& expand_weight,
                                 const std::vector<float>& expand_bias,
                                 const std::vector<float>& depthwise_weight,
                                 const std::vector<float>& depthwise_bias,
                                 const KernelConfig& config, int tile_width)
    : rt_(rt),
      desc_(desc),
      config_(config),
      tile_width_(tile_width != 0 ? tile_width : expandTileWidth(rt.resolve(config), desc.stride)) {
  const std::string op = "expand_depthwise";
  require(desc.cin > 0 && desc.hidden > 0, op, "channel counts must be positive");
  require(desc.stride == 1 || desc.stride == 2, op,
          "stride must be 1 or 2, got " + std::to_string(desc.stride));
  require(tile_width_ >= 1 && tile_width_ <= 16, op,
          "tile width must be 1..16 pixels, got " + std::to_string(tile_width_));
  requireWeightCount(op, expand_weight.size(), static_cast<std::size_t>(desc.hidden) * desc.cin,
                     "expansion: hidden x cin x 1 x 1");
  requireBiasCount(op, expand_bias.size(), desc.hidden);
  requireWeightCount(op, depthwise_weight.size(), static_cast<std::size_t>(desc.hidden) * 9,
                     "depthwise: hidden x 1 x 3 x 3");
  requireBiasCount(op, depthwise_bias.size(), desc.hidden);
  const int cb = config.cb;
  const std::size_t cin_pad = static_cast<std::size_t>(ceilDiv(desc.cin, cb)) * cb;
  expand_weight_ = uploadWeights(  // rows (hidden block) of cin_pad blocks
      rt, packPointwiseWeight(expand_weight, desc.hidden, desc.cin, cb, 1), cin_pad, config);
  expand_bias_ = uploadValues(rt, biasOrZeros(expand_bias, desc.hidden, cb), config);
  depthwise_weight_ = uploadWeights(  // rows (hidden block) of 3x3 taps
      rt, packDepthwiseWeight(depthwise_weight, desc.hidden, cb), 9, config);
  depthwise_bias_ = uploadValues(rt, biasOrZeros(depthwise_bias, desc.hidden, cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& ExpandDepthwise::kernel(bool residual) const {
  return kernels_.get(rt_, config_, desc_.act,
                      {{"STRIDE", desc_.stride},
                       {"TW", tile_width_},
                       {"EXPAND_ACT", static_cast<long>(desc_.expand_act)}},
                      residual);
}

Shape ExpandDepthwise::outputShape(const Shape& in) const {
  return {desc_.hidden, convOutSize(in.h, 3, desc_.stride), convOutSize(in.w, 3, desc_.stride)};
}

void ExpandDepthwise::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                              const std::string& label) const {
  const std::string op = "expand_depthwise";
  const Shape own = outputShape(in.shape());
  requireEpilogueArgs(op, in, desc_.cin, own, out, epi, config_);
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), in.shape().c, expand_weight_, expand_bias_, depthwise_weight_,
            depthwise_bias_, residualArg(epi, in), out.arg(), epi.channel_offset, desc_.hidden);
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(own.w, tile_width_));
  rt_.launch(k,
             runtime::Range(tiles, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             runtime::Range(kLocalTiles, 1, 1), label);
}

}  // namespace banet::ops
