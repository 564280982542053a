#include "host/ops/deconv_context_upsample.h"

#include "host/ops/conv2d.h"

namespace banet::ops {
namespace {
constexpr int kCpuTileWidth = 4;  // TW in cl_kernels/conv_transpose2d.cl
constexpr int kStride = 2;        // its STRIDE
}  // namespace

DeconvContextUpsample::DeconvContextUpsample(runtime::Runtime& rt,
                                             const DeconvContextUpsampleDesc& desc,
                                             const std::vector<float>& weight,
                                             const std::vector<float>& bias,
                                             const KernelConfig& config)
    : rt_(rt),
      desc_(desc),
      config_(config),
      out_layout_(desc.narrow_output ? narrowLayout(config) : config),
      tile_width_(tileWidth(rt.resolve(config), kCpuTileWidth)) {
  const std::string op = "deconv_context_upsample";
  require(desc.cin > 0, op, "the channel count must be positive");
  requireWeightCount(op, weight.size(),
                     static_cast<std::size_t>(desc.cin) * kTaps * kKernel * kKernel,
                     "cin x 9 x 4 x 4");
  requireBiasCount(op, bias.size(), kTaps);
  weight_ = uploadTapWeights(rt, weight, kTaps, desc.cin, kKernel * kKernel, true, config);
  bias_ = uploadValues(rt, biasOrZeros(bias, kTaps, config.cb), config);
  KernelDefines defines{{"CONTEXT_UPSAMPLE", 1}, {"KSIZE", kKernel}, {"TW", tile_width_}};
  if (out_layout_.cb != config.cb) defines.set("OUT_CB", out_layout_.cb);
  kernel_ = rt.kernel("conv_transpose2d", "conv_transpose2d_context_upsample", config, defines);
}

void DeconvContextUpsample::enqueue(const DeviceTensor& features, const DeviceTensor& disparity,
                                    DeviceTensor& out, const std::string& label) const {
  const std::string op = "deconv_context_upsample";
  require(static_cast<bool>(disparity), op, "disparity tensor is not allocated");
  const Shape coarse{1, disparity.shape().h, disparity.shape().w};
  requireTensor(disparity, op, "disparity", coarse, config_);
  requireTensor(features, op, "features", {desc_.cin, 2 * coarse.h, 2 * coarse.w}, config_);
  const Shape own{1, kFactor * coarse.h, kFactor * coarse.w};
  requireOutput(out, {}, own, op, out_layout_, {&features, &disparity});
  require(out.shape() == own, op,
          "output has shape " + out.shape().str() + ", expected " + own.str());
  kernel_.setArgs(features.arg(), desc_.cin, weight_, bias_, disparity.arg(), out.arg());
  // Per parity class an output row has the features' width in pixels, tiled by TW.
  const std::size_t items_x =
      static_cast<std::size_t>(kStride) * ceilDiv(features.shape().w, tile_width_);
  const auto rows = static_cast<std::size_t>(own.h);
  rt_.launch(kernel_, runtime::Range(items_x, rows, 1), localSize3d(items_x, rows), label);
}

}  // namespace banet::ops
