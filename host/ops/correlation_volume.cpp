#include "host/ops/correlation_volume.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/correlation_volume.cl
}

CorrelationVolume::CorrelationVolume(runtime::Runtime& rt, const CorrelationVolumeDesc& desc,
                                     const std::vector<float>& mean_weight,
                                     const KernelConfig& config)
    : rt_(rt), desc_(desc), config_(config) {
  const std::string op = "correlation_volume";
  require(desc.channels > 0, op, "channel count must be positive");
  require(desc.disparities > 0, op, "disparity count must be positive");
  require(mean_weight.size() == static_cast<std::size_t>(desc.channels), op,
          "mean weight has " + std::to_string(mean_weight.size()) + " values, expected " +
              std::to_string(desc.channels) + " (1 x C x 1 x 1)");
  kernel_ = rt.kernel("correlation_volume", "correlation_volume", config,
                      KernelDefines{{"TW", tileWidth(rt.resolve(config), kTileWidth)}});
  // Padded to whole blocks: the kernel loads the weights a block at a time.
  mean_weight_ = uploadValues(rt, padChannels(mean_weight, desc.channels, config.cb), config);
}

Shape CorrelationVolume::outputShape(const Shape& in) const {
  return {desc_.disparities, in.h, in.w};
}

void CorrelationVolume::enqueue(const DeviceTensor& left, const DeviceTensor& right,
                                DeviceTensor& out, const std::string& label) const {
  const std::string op = "correlation_volume";
  require(static_cast<bool>(left), op, "left tensor is not allocated");
  const Shape in{desc_.channels, left.shape().h, left.shape().w};
  requireTensor(left, op, "left", in, config_);
  requireTensor(right, op, "right", in, config_);
  const Shape own = outputShape(in);
  requireOutput(out, {}, own, op, config_, {&left, &right});
  require(out.shape() == own, op,
          "output has shape " + out.shape().str() + ", expected " + own.str());
  kernel_.setArgs(left.arg(), right.arg(), desc_.channels, mean_weight_, out.arg(),
                  desc_.disparities);
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(in.w, tileWidth(kernel_.config(), kTileWidth)));
  rt_.launch(kernel_,
             runtime::Range(tiles, static_cast<std::size_t>(in.h),
                            static_cast<std::size_t>(ceilDiv(desc_.disparities, config_.cb))),
             localSize3d(tiles, static_cast<std::size_t>(in.h)), label);
}

}  // namespace banet::ops
