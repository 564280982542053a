#include "host/ops/conv3d.h"

#include "host/ops/conv2d.h"

namespace banet::ops {
namespace {
constexpr int kCpuTileWidth = 4;  // TW in cl_kernels/conv2d.cl for CPU-class tiles
}

Conv3d::Conv3d(runtime::Runtime& rt, const Conv3dDesc& desc, const std::vector<float>& weight,
               const std::vector<float>& bias, const KernelConfig& config)
    : rt_(rt),
      desc_(desc),
      config_(config),
      tile_width_(tileWidth(rt.resolve(config), kCpuTileWidth)) {
  const std::string op = "conv3d";
  require(desc.cin > 0 && desc.cout > 0, op, "channel counts must be positive");
  require(desc.cout > 1, op,
          "a one-channel output volume (its depth in the channel lanes) is not supported; "
          "cout must be at least 2");
  require(desc.ksize == 1 || desc.ksize == 3, op,
          "kernel size must be 1 or 3, got " + std::to_string(desc.ksize));
  require(desc.stride == 1 || desc.stride == 2, op,
          "stride must be 1 or 2, got " + std::to_string(desc.stride));
  const int taps = desc.ksize * desc.ksize * desc.ksize;
  requireWeightCount(op, weight.size(), static_cast<std::size_t>(desc.cout) * desc.cin * taps,
                     "cout x cin x k x k x k");
  requireBiasCount(op, bias.size(), desc.cout);
  weight_ = uploadTapWeights(rt, weight, desc.cout, desc.cin, taps, false, config);
  bias_ = uploadValues(rt, biasOrZeros(bias, desc.cout, config.cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& Conv3d::kernel(bool residual) const {
  // A 1×1×1 stride-1 conv maps each row to itself: the kernel's plane path, no slices. A
  // one-channel input holds its depth in the lanes (volume.h), which only the slices path reads.
  const bool depth_lanes = desc_.cin == 1;
  const bool slices = desc_.ksize > 1 || desc_.stride > 1 || depth_lanes;
  return kernels_.get(rt_, config_, desc_.act,
                      {{"KSIZE", desc_.ksize},
                       {"KSIZE_D", desc_.ksize},
                       {"SLICES", slices ? 1 : 0},
                       {"IN_DEPTH_LANES", depth_lanes ? 1 : 0},
                       {"STRIDE", desc_.stride},
                       {"TW", tile_width_}},
                      residual);
}

VolumeShape Conv3d::outputShape(const VolumeShape& in) const {
  return {desc_.cout, convOutSize(in.d, desc_.ksize, desc_.stride),
          convOutSize(in.h, desc_.ksize, desc_.stride),
          convOutSize(in.w, desc_.ksize, desc_.stride)};
}

void Conv3d::enqueue(const DeviceTensor& in, const VolumeShape& in_shape, DeviceTensor& out,
                     const Epilogue& epi, const std::string& label) const {
  const std::string op = "conv3d";
  requireVolume(in, op, "input", in_shape, desc_.cin, config_);
  const VolumeShape own = outputShape(in_shape);
  requireOutput(out, epi, own.planes(), op, config_, {&in, epi.residual});
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), in_shape.c, in_shape.d, weight_, bias_, residualArg(epi, in), out.arg(),
            epi.channel_offset, desc_.cout, own.d);
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(own.w, tile_width_));
  const std::size_t rows = static_cast<std::size_t>(own.d) * own.h;
  rt_.launch(k, runtime::Range(tiles, rows, static_cast<std::size_t>(ceilDiv(own.c, config_.cb))),
             localSize3d(tiles, rows), label);
}

}  // namespace banet::ops
