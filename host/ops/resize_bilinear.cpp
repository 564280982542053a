#include "host/ops/resize_bilinear.h"

namespace banet::ops {
namespace {
constexpr int kTileWidth = 4;  // TW in cl_kernels/resize_bilinear.cl
}

ResizeBilinear::ResizeBilinear(runtime::Runtime& rt, const ResizeBilinearDesc& desc,
                               const KernelConfig& config)
    : rt_(rt),
      desc_(desc),
      config_(config),
      out_layout_(desc.narrow_output ? narrowLayout(config) : config) {
  require(desc.out_h > 0 && desc.out_w > 0, "resize_bilinear",
          "output size must be positive, got " + std::to_string(desc.out_h) + "x" +
              std::to_string(desc.out_w));
  const int tw = tileWidth(rt.resolve(config), kTileWidth);
  KernelDefines defines{{"TW", tw}, {"HAS_RESIDUAL", 0}};
  if (out_layout_.cb != config.cb) {  // a narrow output takes no residual
    defines.set("OUT_CB", out_layout_.cb);
    kernel_ = rt.kernel("resize_bilinear", "resize_bilinear", config, defines);
    return;
  }
  kernel_ = rt.kernel("resize_bilinear", "resize_bilinear", config, defines);
  with_residual_ =
      rt.kernel("resize_bilinear", "resize_bilinear", config, defines.set("HAS_RESIDUAL", 1));
}

Shape ResizeBilinear::outputShape(const Shape& in) const {
  return {in.c, desc_.out_h, desc_.out_w};
}

void ResizeBilinear::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                             const std::string& label) const {
  const std::string op = "resize_bilinear";
  const Shape own = outputShape(in.shape());
  requireTensor(in, op, "input", {in.shape().c, in.shape().h, in.shape().w}, config_);
  requireOutput(out, epi, own, op, out_layout_, {&in, epi.residual});
  if (desc_.narrow_output)
    require(epi.residual == nullptr && epi.channel_offset == 0 && out.shape().c == own.c &&
                own.c <= kNarrowBlock,
            op,
            "a narrow output of at most " + std::to_string(kNarrowBlock) +
                " channels is written whole, without a residual");
  // PyTorch's scale for a given output size (no scale_factor): in / out, in float.
  const float scale_y = static_cast<float>(in.shape().h) / static_cast<float>(own.h);
  const float scale_x = static_cast<float>(in.shape().w) / static_cast<float>(own.w);
  const runtime::Kernel& k = epi.residual != nullptr ? with_residual_ : kernel_;
  k.setArgs(in.arg(), residualArg(epi, in), out.arg(), epi.channel_offset, own.c, scale_y, scale_x);
  const std::size_t tiles =
      static_cast<std::size_t>(ceilDiv(own.w, tileWidth(k.config(), kTileWidth)));
  rt_.launch(k,
             runtime::Range(tiles, static_cast<std::size_t>(own.h),
                            static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             localSize3d(tiles, static_cast<std::size_t>(own.h)), label);
}

}  // namespace banet::ops
