#include "host/ops/l2_normalize.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/l2_normalize.cl
}

L2Normalize::L2Normalize(runtime::Runtime& rt, const L2NormalizeDesc& desc,
                         const KernelConfig& config)
    : rt_(rt), desc_(desc), config_(config) {
  require(desc.channels > 0, "l2_normalize", "channel count must be positive");
  kernel_ = rt.kernel("l2_normalize", "l2_normalize", config,
                      KernelDefines{{"TW", tileWidth(rt.resolve(config), kTileWidth)}});
}

void L2Normalize::enqueue(const DeviceTensor& in, DeviceTensor& out,
                          const std::string& label) const {
  const std::string op = "l2_normalize";
  require(static_cast<bool>(in), op, "input tensor is not allocated");
  const Shape own{desc_.channels, in.shape().h, in.shape().w};
  requireTensor(in, op, "input", own, config_);
  requireTensor(out, op, "output", own, config_);
  // In place reads each value before its work-item writes it; an image cannot be both.
  if (config_.storage == Storage::kImage)
    require(out.mem() != in.mem(), op, "with image storage the output must not alias the input");
  kernel_.setArgs(in.arg(), desc_.channels, out.arg());
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(own.w, tileWidth(kernel_.config(), kTileWidth)));
  rt_.launch(kernel_, runtime::Range(tiles, static_cast<std::size_t>(own.h), 1),
             localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops
