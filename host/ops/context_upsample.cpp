#include "host/ops/context_upsample.h"

namespace banet::ops {

ContextUpsample::ContextUpsample(runtime::Runtime& rt, const KernelConfig& config,
                                 bool narrow_output)
    : rt_(rt), config_(config), out_layout_(narrow_output ? narrowLayout(config) : config) {
  KernelDefines defines;
  if (out_layout_.cb != config.cb) defines.set("OUT_CB", out_layout_.cb);
  kernel_ = rt.kernel("context_upsample", "context_upsample", config, defines);
}

Shape ContextUpsample::outputShape(const Shape& disparity) const {
  return {1, kFactor * disparity.h, kFactor * disparity.w};
}

void ContextUpsample::enqueue(const DeviceTensor& disparity, const DeviceTensor& logits,
                              DeviceTensor& out, const std::string& label) const {
  const std::string op = "context_upsample";
  require(static_cast<bool>(disparity), op, "disparity tensor is not allocated");
  const Shape coarse{1, disparity.shape().h, disparity.shape().w};
  requireTensor(disparity, op, "disparity", coarse, config_);
  const Shape own = outputShape(coarse);
  requireTensor(logits, op, "weight logits", {kTaps, own.h, own.w}, config_);
  requireOutput(out, {}, own, op, out_layout_, {&disparity, &logits});
  require(out.shape() == own, op,
          "output has shape " + out.shape().str() + ", expected " + own.str());
  kernel_.setArgs(disparity.arg(), logits.arg(), out.arg());
  // One work-item per coarse pixel (its 4×4 full-resolution pixels).
  const auto columns = static_cast<std::size_t>(coarse.w);
  const auto rows = static_cast<std::size_t>(coarse.h);
  rt_.launch(kernel_, runtime::Range(columns, rows, 1), localSize3d(columns, rows), label);
}

}  // namespace banet::ops
