#include "host/ops/bilateral_split.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/bilateral_split.cl
}

BilateralSplit::BilateralSplit(runtime::Runtime& rt, const BilateralSplitDesc& desc,
                               const KernelConfig& config)
    : rt_(rt), desc_(desc), config_(config) {
  require(desc.channels > 0, "bilateral_split", "channel count must be positive");
  kernel_ = rt.kernel("bilateral_split", "bilateral_split", config,
                      KernelDefines{{"TW", tileWidth(rt.resolve(config), kTileWidth)}});
}

void BilateralSplit::enqueue(const DeviceTensor& cv, const DeviceTensor& attention,
                             DeviceTensor& detail, DeviceTensor& smooth,
                             const std::string& label) const {
  require(static_cast<bool>(cv), "bilateral_split", "cost volume tensor is not allocated");
  const Shape own{desc_.channels, cv.shape().h, cv.shape().w};
  launch(cv, own, own.h, attention, detail, smooth, label);
}

void BilateralSplit::enqueue(const DeviceTensor& cv, const VolumeShape& shape,
                             const DeviceTensor& attention, DeviceTensor& detail,
                             DeviceTensor& smooth, const std::string& label) const {
  requireVolume(cv, "bilateral_split", "cost volume", shape, desc_.channels, config_);
  launch(cv, shape.planes(), shape.h, attention, detail, smooth, label);
}

void BilateralSplit::launch(const DeviceTensor& cv, const Shape& own, int slice_rows,
                            const DeviceTensor& attention, DeviceTensor& detail,
                            DeviceTensor& smooth, const std::string& label) const {
  const std::string op = "bilateral_split";
  requireTensor(cv, op, "cost volume", own, config_);
  requireTensor(attention, op, "attention", {1, slice_rows, own.w}, config_);
  for (DeviceTensor* out : {&detail, &smooth}) {
    requireOutput(*out, {}, own, op, config_, {&cv, &attention});
    require(out->shape() == own, op,
            "output has shape " + out->shape().str() + ", expected " + own.str());
  }
  require(detail.mem() != smooth.mem(), op, "the two outputs must be distinct tensors");
  kernel_.setArgs(cv.arg(), attention.arg(), own.c, detail.arg(), smooth.arg());
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(own.w, tileWidth(kernel_.config(), kTileWidth)));
  rt_.launch(kernel_,
             runtime::Range(tiles, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops
