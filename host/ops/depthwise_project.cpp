#include "host/ops/depthwise_project.h"

#include <algorithm>

#include "host/ops/depthwise_conv.h"
#include "host/ops/pointwise_conv.h"

namespace banet::ops {
namespace {
// Work-group: 16 tiles of one row, the kernel's local tile (LOCAL_TILES).
constexpr int kLocalTiles = 16;
}  // namespace

DepthwiseProjectTile defaultDepthwiseProjectTile(const KernelConfig& resolved) {
  if (resolved.tiles == TileClass::kGpu) return {2, 1};
  // cb 16: a float16 takes two AVX2 registers, so 2 pixels x 2 blocks; cb 4/8: 4 x 2.
  if (resolved.cb >= 16) return {2, 2};
  return {4, 2};
}

std::size_t depthwiseProjectLocalBytes(const KernelConfig& resolved, DepthwiseProjectTile tile,
                                       int hidden) {
  // ACC is half only with native fp16 arithmetic; emulated fp16 computes in float.
  const std::size_t acc_bytes =
      resolved.precision == Precision::kF16 && !resolved.fp16_emulated ? 2 : 4;
  return static_cast<std::size_t>(kLocalTiles) * tile.width * ceilDiv(hidden, resolved.cb) *
         resolved.cb * acc_bytes;
}

bool depthwiseProjectPays(const runtime::Runtime& rt, const KernelConfig& resolved, int hidden,
                          int cout) {
  if (resolved.tiles == TileClass::kGpu) return false;
  const DepthwiseProjectTile tile = defaultDepthwiseProjectTile(resolved);
  return cout <= tile.out_blocks * resolved.cb &&
         depthwiseProjectLocalBytes(resolved, tile, hidden) <= rt.device().local_mem_bytes;
}

DepthwiseProject::DepthwiseProject(runtime::Runtime& rt, const DepthwiseProjectDesc& desc,
                                   const std::vector<float>& depthwise_weight,
                                   const std::vector<float>& depthwise_bias,
                                   const std::vector<float>& project_weight,
                                   const std::vector<float>& project_bias,
                                   const KernelConfig& config, DepthwiseProjectTile tile)
    : rt_(rt), desc_(desc), config_(config), tile_(tile) {
  const std::string op = "depthwise_project";
  const KernelConfig resolved = rt.resolve(config);
  if (tile_.width == 0 && tile_.out_blocks == 0) {
    tile_ = defaultDepthwiseProjectTile(resolved);
    // No more blocks than the projection has: the rest would be zero padding's work.
    tile_.out_blocks = std::max(1, std::min(tile_.out_blocks, ceilDiv(desc.cout, resolved.cb)));
  }
  require(desc.hidden > 0 && desc.cout > 0, op, "channel counts must be positive");
  require(desc.stride == 1 || desc.stride == 2, op,
          "stride must be 1 or 2, got " + std::to_string(desc.stride));
  require(tile_.width >= 1 && tile_.width <= 16, op,
          "tile width must be 1..16 pixels, got " + std::to_string(tile_.width));
  require(tile_.out_blocks >= 1 && tile_.out_blocks <= 8, op,
          "tile must have 1..8 output blocks, got " + std::to_string(tile_.out_blocks));
  requireWeightCount(op, depthwise_weight.size(), static_cast<std::size_t>(desc.hidden) * 9,
                     "depthwise: hidden x 1 x 3 x 3");
  requireBiasCount(op, depthwise_bias.size(), desc.hidden);
  requireWeightCount(op, project_weight.size(), static_cast<std::size_t>(desc.cout) * desc.hidden,
                     "projection: cout x hidden x 1 x 1");
  requireBiasCount(op, project_bias.size(), desc.cout);
  const std::size_t local = depthwiseProjectLocalBytes(resolved, tile_, desc.hidden);
  require(local <= rt.device().local_mem_bytes, op,
          "its local tile of " + std::to_string(local) + " bytes (" + std::to_string(desc.hidden) +
              " channels) exceeds the device's " + std::to_string(rt.device().local_mem_bytes) +
              " bytes of local memory");
  const int cb = config.cb;
  depthwise_weight_ = uploadWeights(  // rows (hidden block) of 3x3 taps
      rt, packDepthwiseWeight(depthwise_weight, desc.hidden, cb), 9, config);
  depthwise_bias_ = uploadValues(rt, biasOrZeros(depthwise_bias, desc.hidden, cb), config);
  const std::size_t hidden_pad = static_cast<std::size_t>(ceilDiv(desc.hidden, cb)) * cb;
  project_weight_ = uploadWeights(  // rows (group) of hidden_pad x OB blocks
      rt, packPointwiseWeight(project_weight, desc.cout, desc.hidden, cb, tile_.out_blocks),
      hidden_pad * tile_.out_blocks, config);
  project_bias_ = uploadValues(rt, biasOrZeros(project_bias, desc.cout, cb), config);
  (void)kernel(false);  // build errors surface at construction
}

const runtime::Kernel& DepthwiseProject::kernel(bool residual) const {
  return kernels_.get(rt_, config_, desc_.act,
                      {{"STRIDE", desc_.stride},
                       {"TW", tile_.width},
                       {"OB", tile_.out_blocks},
                       {"HIDDEN_BLOCKS", ceilDiv(desc_.hidden, config_.cb)},
                       {"LOCAL_TILES", kLocalTiles},
                       {"DW_ACT", static_cast<long>(desc_.dw_act)}},
                      residual);
}

Shape DepthwiseProject::outputShape(const Shape& in) const {
  return {desc_.cout, convOutSize(in.h, 3, desc_.stride), convOutSize(in.w, 3, desc_.stride)};
}

void DepthwiseProject::enqueue(const DeviceTensor& in, DeviceTensor& out, const Epilogue& epi,
                               const std::string& label) const {
  const std::string op = "depthwise_project";
  const Shape own = outputShape(in.shape());
  requireEpilogueArgs(op, in, desc_.hidden, own, out, epi, config_);
  const runtime::Kernel& k = kernel(epi.residual != nullptr);
  k.setArgs(in.arg(), depthwise_weight_, depthwise_bias_, project_weight_, project_bias_,
            residualArg(epi, in), out.arg(), epi.channel_offset, desc_.cout);
  const int groups = ceilDiv(ceilDiv(own.c, config_.cb), tile_.out_blocks);
  const std::size_t tiles = static_cast<std::size_t>(ceilDiv(own.w, tile_.width));
  rt_.launch(
      k, runtime::Range(tiles, static_cast<std::size_t>(own.h), static_cast<std::size_t>(groups)),
      runtime::Range(kLocalTiles, 1, 1), label);
}

}  // namespace banet::ops
