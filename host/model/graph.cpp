#include "host/model/graph.h"

#include <stdexcept>

namespace banet::model {

const char* layerKindName(LayerKind kind) {
  switch (kind) {
    case LayerKind::kConv:
      return "conv";
    case LayerKind::kPointwise:
      return "pointwise";
    case LayerKind::kDepthwise:
      return "depthwise";
    case LayerKind::kDeconv:
      return "deconv";
    case LayerKind::kResize:
      return "resize";
    case LayerKind::kCorrelation:
      return "correlation";
    case LayerKind::kSplit:
      return "split";
    case LayerKind::kMultiply:
      return "multiply";
    case LayerKind::kRegression:
      return "regression";
    case LayerKind::kUpsample:
      return "upsample";
    case LayerKind::kExpandDepthwise:
      return "expand_depthwise";
    case LayerKind::kNormalize:
      return "normalize";
    case LayerKind::kConv3d:
      return "conv3d";
    case LayerKind::kDeconv3d:
      return "deconv3d";
    case LayerKind::kDeconvUpsample:
      return "deconv_upsample";
    case LayerKind::kDepthwiseProject:
      return "depthwise_project";
  }
  return "unknown";
}

const char* stageName(Stage stage) {
  switch (stage) {
    case Stage::kFeatures:
      return "features";
    case Stage::kCorrelation:
      return "correlation";
    case Stage::kAttention:
      return "attention";
    case Stage::kDetailAggregation:
      return "detail_aggregation";
    case Stage::kSmoothAggregation:
      return "smooth_aggregation";
    case Stage::kRegressionUpsample:
      return "regression_upsample";
  }
  return "unknown";
}

const TensorSpec& Graph::tensor(const std::string& name) const {
  for (const auto& t : tensors)
    if (t.name == name) return t;
  throw std::out_of_range("no tensor named " + name);
}

Stage Graph::stageOf(const std::string& label) const {
  for (const auto& l : layers)
    if (l.name == label) return l.stage;
  return Stage::kRegressionUpsample;
}

}  // namespace banet::model
