#include "host/ops/conv_transpose3d.h"

#include "host/ops/conv2d.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/conv_transpose2d.cl
constexpr int kStride = 2;     // STRIDE there
constexpr int kSize = 4;       // KSIZE: BANet-3D's only transposed 3-D conv
constexpr int kTaps = kSize * kSize * kSize;
}  // namespace

ConvTranspose3d::ConvTranspose3d(runtime::Runtime& rt, const ConvTranspose3dDesc& desc,
                                 const std::vector<float>& weight, const std::vector<float>& bias,
                                 const KernelConfig& config)
    : rt_(rt),
      desc_(desc),
      config_(config),
      tile_width_(tileWidth(rt.resolve(config), kTileWidth)) {
  const std::string op = "conv_transpose3d";
  require(desc.cin > 0 && desc.cout > 0, op, "channel counts must be positive");
  require(desc.cin > 1, op,
          "a one-channel input volume (its depth in the channel lanes) is not supported; "
          "cin must be at least 2");
  requireWeightCount(op, weight.size(), static_cast<std::size_t>(desc.cin) * desc.cout * kTaps,
                     "cin x cout x 4 x 4 x 4");
  requireBiasCount(op, bias.size(), desc.cout);
  if (depthLanes()) {
    // [tap][cin_pad]: the input channels in the lanes, PyTorch's [cin][1][taps] transposed.
    const int cin_pad = ceilDiv(desc.cin, config.cb) * config.cb;
    std::vector<float> packed(static_cast<std::size_t>(kTaps) * cin_pad, 0.0f);
    for (int ic = 0; ic < desc.cin; ++ic)
      for (int t = 0; t < kTaps; ++t)
        packed[static_cast<std::size_t>(t) * cin_pad + ic] =
            weight[static_cast<std::size_t>(ic) * kTaps + t];
    weight_ = uploadWeights(rt, packed, static_cast<std::size_t>(cin_pad / config.cb), config);
  } else {
    weight_ = uploadTapWeights(rt, weight, desc.cout, desc.cin, kTaps, true, config);
  }
  bias_ = uploadValues(rt, biasOrZeros(bias, desc.cout, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& ConvTranspose3d::kernel(bool residual) const {
  return kernels_.get(rt_, config_, desc_.act,
                      {{"KSIZE", kSize},
                       {"SLICES", 1},
                       {"OUT_DEPTH_LANES", depthLanes() ? 1 : 0},
                       {"TW", tile_width_}},
                      residual);
}

VolumeShape ConvTranspose3d::outputShape(const VolumeShape& in) const {
  return {desc_.cout, in.d * kStride, in.h * kStride, in.w * kStride};
}

void ConvTranspose3d::enqueue(const DeviceTensor& in, const VolumeShape& in_shape,
                              DeviceTensor& out, const Epilogue& epi,
                              const std::string& label) const {
  const std::string op = "conv_transpose3d";
  requireVolume(in, op, "input", in_shape, desc_.cin, config_);
  const VolumeShape own = outputShape(in_shape);
  requireOutput(out, epi, own.planes(), op, config_, {&in, epi.residual});
  if (depthLanes())
    require(epi.channel_offset == 0 && out.shape().c == own.d, op,
            "a one-channel volume is written whole (its " + std::to_string(own.d) +
                " slices as channels): the output must be " + own.planes().str() +
                " at channel offset 0");
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), in_shape.c, in_shape.d, weight_, bias_, residualArg(epi, in), out.arg(),
            epi.channel_offset, desc_.cout, own.d);
  // Per parity class an output row has in_w pixels, tiled by TW; rows of every slice, in
  // blocks of output channels, or (depth in the lanes) one slice's rows in blocks of depths.
  const std::size_t items_x = static_cast<std::size_t>(kStride) * ceilDiv(in_shape.w, tile_width_);
  const std::size_t rows = static_cast<std::size_t>(depthLanes() ? 1 : own.d) * own.h;
  const int blocked = depthLanes() ? own.d : own.c;
  rt_.launch(k,
             runtime::Range(items_x, rows, static_cast<std::size_t>(ceilDiv(blocked, config_.cb))),
             localSize3d(items_x, rows), label);
}

}  // namespace banet::ops
