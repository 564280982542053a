#include "bench/banet_bench/layer_cost.h"

namespace banet::bench {

namespace {

double blocked(int channels, int cb) {
  return static_cast<double>((channels + cb - 1) / cb * cb);
}

bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

}  // namespace

LayerCost layerCost(const model::Graph& graph, const model::LayerSpec& layer, int padded_width,
                    int padded_height, const KernelConfig& config) {
  using model::LayerKind;
  const auto pixels = [&](const std::string& tensor) {
    const int s = graph.tensor(tensor).scale;
    return static_cast<double>(padded_width / s) * (padded_height / s);
  };
  const double storage = static_cast<double>(config.storageBytes());
  LayerCost cost;
  for (const auto& in : layer.inputs)
    cost.bytes += blocked(graph.tensor(in).channels, config.cb) * pixels(in) * storage;
  if (!layer.residual.empty())
    cost.bytes += blocked(layer.cout, config.cb) * pixels(layer.residual) * storage;
  for (const auto& out : layer.outputs)
    cost.bytes += blocked(layer.cout, config.cb) * pixels(out) * storage;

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
    case LayerKind::kDeconv:
      weights = static_cast<double>(layer.cin) * layer.cout * k2;
      cost.macs = weights * in_pixels;
      break;
    case LayerKind::kCorrelation:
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

int stageOf(const std::string& label) {
  if (startsWith(label, "fnet.") || startsWith(label, "stem_")) return 0;
  if (startsWith(label, "build_cv") || startsWith(label, "cost_stem")) return 1;
  if (startsWith(label, "spa_att") || startsWith(label, "bilateral_split")) return 2;
  if (startsWith(label, "cost_agg0")) return 3;
  if (startsWith(label, "cost_agg1")) return 4;
  return 5;
}

}  // namespace banet::bench
