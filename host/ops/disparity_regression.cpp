#include "host/ops/disparity_regression.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/disparity_regression.cl
}

DisparityRegression::DisparityRegression(runtime::Runtime& rt, const DisparityRegressionDesc& desc,
                                         const KernelConfig& config)
    : rt_(rt), desc_(desc), config_(config) {
  require(desc.disparities > 0, "disparity_regression", "disparity count must be positive");
  // D is a build option: the kernel keeps a pixel's D costs in registers. The variant
  // with confidence is built on its first use: most runs never ask for it, and each
  // variant is a program build (seconds on PoCL) at every start-up.
  kernel_ = buildKernel(false);
}

runtime::Kernel DisparityRegression::buildKernel(bool with_confidence) const {
  return rt_.kernel("disparity_regression", "disparity_regression", config_,
                    {{"TW", tileWidth(rt_.resolve(config_), kTileWidth)},
                     {"DISPARITIES", desc_.disparities},
                     {"HAS_CONFIDENCE", with_confidence ? 1 : 0}});
}

Shape DisparityRegression::outputShape(const Shape& in) const {
  return {1, in.h, in.w};
}

void DisparityRegression::enqueue(const DeviceTensor& agg0, const DeviceTensor& agg1,
                                  const DeviceTensor& attention, DeviceTensor& disparity,
                                  DeviceTensor* confidence, const std::string& label) const {
  const std::string op = "disparity_regression";
  require(static_cast<bool>(agg0), op, "agg0 tensor is not allocated");
  const Shape own{1, agg0.shape().h, agg0.shape().w};
  const Shape in{desc_.disparities, own.h, own.w};
  requireTensor(agg0, op, "agg0", in, config_);
  requireTensor(agg1, op, "agg1", in, config_);
  requireTensor(attention, op, "attention", own, config_);
  requireOutput(disparity, {}, own, op, config_, {&agg0, &agg1, &attention});
  require(disparity.shape() == own, op,
          "disparity output has shape " + disparity.shape().str() + ", expected " + own.str());
  if (confidence != nullptr) {
    requireOutput(*confidence, {}, own, op, config_, {&agg0, &agg1, &attention, &disparity});
    require(confidence->shape() == own, op,
            "confidence output has shape " + confidence->shape().str() + ", expected " + own.str());
  }
  // Without confidence the kernel is built with HAS_CONFIDENCE=0 and never writes it; an
  // image argument cannot be NULL, so the disparity stands in.
  if (confidence != nullptr && !with_confidence_) with_confidence_ = buildKernel(true);
  const runtime::Kernel& k = confidence != nullptr ? with_confidence_ : kernel_;
  k.setArgs(agg0.arg(), agg1.arg(), attention.arg(), disparity.arg(),
            (confidence != nullptr ? *confidence : disparity).arg());
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(own.w, tileWidth(k.config(), kTileWidth)));
  rt_.launch(k, runtime::Range(tiles, static_cast<std::size_t>(own.h), 1),
             localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops
