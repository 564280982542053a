#include "host/ops/conv_transpose2d.h"

#include "host/ops/conv2d.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/conv_transpose2d.cl
constexpr int kStride = 2;     // STRIDE there
}  // namespace

std::vector<float> packConvTransposeWeight(const std::vector<float>& w, int cin, int cout, int k,
                                           int cb) {
  return packTransposedTapWeights(w, cin, cout, k * k, cb);
}

std::vector<float> packTransposedTapWeights(const std::vector<float>& w, int cin, int cout,
                                            int taps, int cb) {
  // The kernel reads the same blocked layout as conv2d's; only PyTorch's source order
  // differs ([cin][cout][taps]), so swap the first two axes and pack as a conv weight.
  std::vector<float> swapped(w.size());
  for (int ic = 0; ic < cin; ++ic)
    for (int oc = 0; oc < cout; ++oc)
      for (int t = 0; t < taps; ++t)
        swapped[(static_cast<std::size_t>(oc) * cin + ic) * taps + t] =
            w[(static_cast<std::size_t>(ic) * cout + oc) * taps + t];
  return packTapWeights(swapped, cout, cin, taps, cb);
}

ConvTranspose2d::ConvTranspose2d(runtime::Runtime& rt, const ConvTranspose2dDesc& desc,
                                 const std::vector<float>& weight, const std::vector<float>& bias,
                                 const KernelConfig& config)
    : rt_(rt),
      desc_(desc),
      config_(config),
      tile_width_(tileWidth(rt.resolve(config), kTileWidth)) {
  const std::string op = "conv_transpose2d";
  require(desc.cin > 0 && desc.cout > 0, op, "channel counts must be positive");
  require(desc.ksize == 3 || desc.ksize == 4, op,
          "kernel size must be 3 or 4, got " + std::to_string(desc.ksize));
  const std::size_t expected =
      static_cast<std::size_t>(desc.cin) * desc.cout * desc.ksize * desc.ksize;
  requireWeightCount(op, weight.size(), expected, "cin x cout x k x k");
  requireBiasCount(op, bias.size(), desc.cout);
  weight_ =
      uploadTapWeights(rt, weight, desc.cout, desc.cin, desc.ksize * desc.ksize, true, config);
  bias_ = uploadValues(rt, biasOrZeros(bias, desc.cout, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& ConvTranspose2d::kernel(bool residual) const {
  return kernels_.get(rt_, config_, desc_.act, {{"KSIZE", desc_.ksize}, {"TW", tile_width_}},
                      residual);
}

Shape ConvTranspose2d::outputShape(const Shape& in) const {
  // (in − 1)·2 − 2·1 + k + output_padding with output_padding = 4 − k.
  return {desc_.cout, in.h * kStride, in.w * kStride};
}

void ConvTranspose2d::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                              const std::string& label) const {
  const std::string op = "conv_transpose2d";
  const Shape own = outputShape(in.shape());
  requireEpilogueArgs(op, in, desc_.cin, own, out, epi, config_);
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), in.shape().c, 1, weight_, bias_, residualArg(epi, in), out.arg(),
            epi.channel_offset, desc_.cout, 1);  // depths 1: a plane
  // Per parity class an output row has in_w pixels, tiled by TW.
  const std::size_t items_x =
      static_cast<std::size_t>(kStride) * ceilDiv(in.shape().w, tile_width_);
  rt_.launch(k,
             runtime::Range(items_x, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             localSize3d(items_x, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops
