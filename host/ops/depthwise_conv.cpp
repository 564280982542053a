#include "host/ops/depthwise_conv.h"

namespace banet::ops {
namespace {
// Work-group: 16 tiles of one row, measured 10-25% faster than 4x4 tiles x rows on PoCL.
// Fixed, so PoCL compiles once per (kernel, local size) rather than once per image shape.
constexpr std::size_t kLocalTiles = 16;
}  // namespace

std::vector<float> packDepthwiseWeight(const std::vector<float>& w, int channels, int cb) {
  std::vector<float> out(static_cast<std::size_t>(ceilDiv(channels, cb)) * 9 * cb, 0.0f);
  for (int c = 0; c < channels; ++c)
    for (int tap = 0; tap < 9; ++tap)
      out[(static_cast<std::size_t>(c / cb) * 9 + tap) * cb + c % cb] =
          w[static_cast<std::size_t>(c) * 9 + tap];
  return out;
}

DepthwiseConv3x3::DepthwiseConv3x3(runtime::Runtime& rt, const DepthwiseConvDesc& desc,
                                   const std::vector<float>& weight, const std::vector<float>& bias,
                                   const KernelConfig& config, int tile_width)
    : rt_(rt),
      desc_(desc),
      config_(config),
      tile_width_(tile_width != 0 ? tile_width
                                  : ops::tileWidth(rt.resolve(config), kDefaultTileWidth)) {
  const std::string op = "depthwise_conv3x3";
  require(desc.channels > 0, op, "channel count must be positive");
  require(desc.stride == 1 || desc.stride == 2, op,
          "stride must be 1 or 2, got " + std::to_string(desc.stride));
  require(tile_width_ >= 1 && tile_width_ <= 16, op,
          "tile width must be 1..16 pixels, got " + std::to_string(tile_width_));
  const std::size_t expected = static_cast<std::size_t>(desc.channels) * 9;
  requireWeightCount(op, weight.size(), expected, "channels x 1 x 3 x 3");
  requireBiasCount(op, bias.size(), desc.channels);
  weight_ = uploadWeights(rt, packDepthwiseWeight(weight, desc.channels, config.cb),
                          9,  // rows (channel block) of 3x3 taps
                          config);
  bias_ = uploadValues(rt, biasOrZeros(bias, desc.channels, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& DepthwiseConv3x3::kernel(bool residual) const {
  return kernels_.get(rt_, config_, desc_.act, {{"STRIDE", desc_.stride}, {"TW", tile_width_}},
                      residual);
}

Shape DepthwiseConv3x3::outputShape(const Shape& in) const {
  return {desc_.channels, convOutSize(in.h, 3, desc_.stride), convOutSize(in.w, 3, desc_.stride)};
}

void DepthwiseConv3x3::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                               const std::string& label) const {
  const std::string op = "depthwise_conv3x3";
  const Shape own = outputShape(in.shape());
  requireEpilogueArgs(op, in, desc_.channels, own, out, epi, config_);
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), weight_, bias_, residualArg(epi, in), out.arg(), epi.channel_offset,
            desc_.channels);
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(own.w, tile_width_));
  rt_.launch(k,
             runtime::Range(tiles, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             runtime::Range(kLocalTiles, 1, 1), label);
}

}  // namespace banet::ops
