#include "bench/banet_bench/layer_cost.h"

#include <algorithm>

#include "host/model/tensor_plan.h"

namespace banet::bench {

namespace {

double blocked(int channels, int cb) {
  return static_cast<double>((channels + cb - 1) / cb * cb);
}

}  // namespace

LayerCost layerCost(const model::Graph& graph, const model::LayerSpec& layer, int padded_width,
                    int padded_height, const KernelConfig& config) {
  using model::LayerKind;
  const auto pixels = [&](const std::string& tensor) {  // of a volume: all its slices
    const model::TensorSpec& t = graph.tensor(tensor);
    return static_cast<double>(padded_width / t.scale) * (padded_height / t.scale) * t.depth;
  };
  const double storage = static_cast<double>(config.storageBytes());
  // Bytes of `channels` of a tensor in its own block (a narrow one's is 4 lanes); a
  // one-channel volume is its D slices as channels (host/tensor/volume.h), as the memory
  // plan allocates it.
  const auto bytes = [&](const std::string& tensor, int channels) {
    const model::TensorSpec& t = graph.tensor(tensor);
    if (t.channels == 1 && t.depth > 1)
      return static_cast<double>(model::tensorElements(t, config.cb, padded_height, padded_width)) *
             storage;
    return blocked(channels, model::blockOf(t, config.cb)) * pixels(tensor) * storage;
  };
  LayerCost cost;
  for (const auto& in : layer.inputs) cost.bytes += bytes(in, graph.tensor(in).channels);
  if (!layer.residual.empty()) cost.bytes += bytes(layer.residual, layer.cout);
  // An output's own channels (the fused upsampling head computes 9 logits, writes one).
  for (const auto& out : layer.outputs)
    cost.bytes += bytes(out, std::min(layer.cout, graph.tensor(out).channels));

  const double out_pixels = layer.outputs.empty() ? 0 : pixels(layer.outputs[0]);
  const double in_pixels = layer.inputs.empty() ? 0 : pixels(layer.inputs[0]);
  const double k2 = static_cast<double>(layer.ksize) * layer.ksize;
  double weights = 0;
  switch (layer.kind) {
    case LayerKind::kConv:
    case LayerKind::kPointwise:
      weights = static_cast<double>(layer.cin) * layer.cout * k2;
      cost.macs = weights * out_pixels;
      break;
    case LayerKind::kDepthwise:
      weights = static_cast<double>(layer.cout) * 9;
      cost.macs = weights * out_pixels;
      break;
    case LayerKind::kExpandDepthwise: {  // the useful MACs: each expanded pixel once
      const double expand = static_cast<double>(layer.cin) * layer.cout;
      weights = expand + static_cast<double>(layer.cout) * 9;
      cost.macs = expand * in_pixels + static_cast<double>(layer.cout) * 9 * out_pixels;
      break;
    }
    case LayerKind::kDepthwiseProject: {  // the useful MACs: each depthwise pixel once
      const double project = static_cast<double>(layer.cin) * layer.cout;
      weights = project + static_cast<double>(layer.cin) * 9;
      cost.macs = weights * out_pixels;
      break;
    }
    case LayerKind::kDeconv:
    case LayerKind::kDeconvUpsample:  // the deconv's; the softmax and mix are not MACs
      weights = static_cast<double>(layer.cin) * layer.cout * k2;
      cost.macs = weights * in_pixels;
      break;
    case LayerKind::kConv3d:
      weights = static_cast<double>(layer.cin) * layer.cout * k2 * layer.ksize;
      cost.macs = weights * out_pixels;
      break;
    case LayerKind::kDeconv3d:
      weights = static_cast<double>(layer.cin) * layer.cout * k2 * layer.ksize;
      cost.macs = weights * in_pixels;
      break;
    case LayerKind::kCorrelation:  // C per element of D planes (a volume: D slices of 1)
      cost.macs = static_cast<double>(layer.cin) * layer.cout * out_pixels;
      break;
    default:
      break;  // data movement, softmax and guides: no multiply-accumulates counted
  }
  cost.bytes += weights * storage;
  return cost;
}

const char* stageName(int stage) {
  static const char* const names[kStages] = {"feature extraction", "correlation volume",
                                             "attention",          "detail aggregation",
                                             "smooth aggregation", "regression + upsampling"};
  return stage >= 0 && stage < kStages ? names[stage] : "?";
}

}  // namespace banet::bench
