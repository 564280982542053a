#include "host/model/graph_fusion.h"

#include <algorithm>
#include <map>

namespace banet::model {

const char* expandFusionName(ExpandFusion fusion) {
  switch (fusion) {
    case ExpandFusion::kNone:
      return "none";
    case ExpandFusion::kAuto:
      return "auto";
    case ExpandFusion::kStrided:
      return "strided";
    case ExpandFusion::kAll:
      return "all";
  }
  return "unknown";
}

bool expandFusionFromName(const std::string& name, ExpandFusion* fusion) {
  for (ExpandFusion f :
       {ExpandFusion::kNone, ExpandFusion::kAuto, ExpandFusion::kStrided, ExpandFusion::kAll})
    if (name == expandFusionName(f)) {
      *fusion = f;
      return true;
    }
  return false;
}

namespace {

bool chosen(ExpandFusion fusion, const LayerSpec& expansion, const LayerSpec& depthwise) {
  switch (fusion) {
    case ExpandFusion::kNone:
      return false;
    case ExpandFusion::kAuto:
      return depthwise.stride == 2 && expansion.cin <= kAutoMaxInputChannels;
    case ExpandFusion::kStrided:
      return depthwise.stride == 2;
    case ExpandFusion::kAll:
      return true;
  }
  return false;
}

}  // namespace

int fuseExpansions(Graph& graph, ExpandFusion fusion, const std::set<std::string>& keep) {
  if (fusion == ExpandFusion::kNone) return 0;
  std::map<std::string, int> readers;  // layers reading a tensor, as input or residual
  for (const LayerSpec& l : graph.layers) {
    for (const auto& in : l.inputs) ++readers[in];
    if (!l.residual.empty()) ++readers[l.residual];
  }
  std::set<std::string> outputs = {graph.output, graph.left_input, graph.right_input};
  for (const auto& o : graph.optional_outputs) outputs.insert(o.tensor);
  std::vector<LayerSpec> layers;
  std::set<std::string> removed;
  for (std::size_t i = 0; i < graph.layers.size(); ++i) {
    const LayerSpec& e = graph.layers[i];
    const LayerSpec* d = i + 1 < graph.layers.size() ? &graph.layers[i + 1] : nullptr;
    const bool fusable = d != nullptr && e.kind == LayerKind::kPointwise &&
                         d->kind == LayerKind::kDepthwise && e.residual.empty() &&
                         e.out_offset == 0 && e.outputs.size() == 1 && d->inputs.size() == 1 &&
                         d->inputs[0] == e.outputs[0] && readers[e.outputs[0]] == 1 &&
                         keep.count(e.outputs[0]) == 0 && outputs.count(e.outputs[0]) == 0;
    if (!fusable || !chosen(fusion, e, *d)) {
      layers.push_back(e);
      continue;
    }
    LayerSpec fused = *d;
    fused.kind = LayerKind::kExpandDepthwise;
    fused.inputs = e.inputs;
    fused.cin = e.cin;
    fused.fused_before = {e};
    removed.insert(e.outputs[0]);
    layers.push_back(std::move(fused));
    ++i;  // the depthwise conv is part of the fused layer
  }
  graph.layers = std::move(layers);
  auto& t = graph.tensors;
  t.erase(std::remove_if(t.begin(), t.end(),
                         [&](const TensorSpec& s) { return removed.count(s.name) != 0; }),
          t.end());
  return static_cast<int>(removed.size());
}

int fuseUpsamplingHead(Graph& graph, const std::set<std::string>& keep) {
  std::map<std::string, int> readers;
  for (const LayerSpec& l : graph.layers) {
    for (const auto& in : l.inputs) ++readers[in];
    if (!l.residual.empty()) ++readers[l.residual];
  }
  std::set<std::string> outputs = {graph.output, graph.left_input, graph.right_input};
  for (const auto& o : graph.optional_outputs) outputs.insert(o.tensor);
  std::vector<LayerSpec> layers;
  std::set<std::string> removed;
  for (std::size_t i = 0; i < graph.layers.size(); ++i) {
    const LayerSpec& d = graph.layers[i];
    const LayerSpec* u = i + 1 < graph.layers.size() ? &graph.layers[i + 1] : nullptr;
    const bool fusable = u != nullptr && d.kind == LayerKind::kDeconv &&
                         u->kind == LayerKind::kUpsample && d.ksize == 4 && d.cout == 9 &&
                         d.act == ops::Activation::kNone && d.residual.empty() &&
                         d.out_offset == 0 && d.outputs.size() == 1 && u->inputs.size() == 2 &&
                         u->inputs[1] == d.outputs[0] && readers[d.outputs[0]] == 1 &&
                         keep.count(d.outputs[0]) == 0 && outputs.count(d.outputs[0]) == 0;
    if (!fusable) {
      layers.push_back(d);
      continue;
    }
    LayerSpec fused = d;
    fused.kind = LayerKind::kDeconvUpsample;
    fused.inputs = {d.inputs.at(0), u->inputs[0]};
    fused.outputs = u->outputs;
    removed.insert(d.outputs[0]);
    layers.push_back(std::move(fused));
    ++i;  // the upsampling is part of the fused layer
  }
  graph.layers = std::move(layers);
  auto& t = graph.tensors;
  t.erase(std::remove_if(t.begin(), t.end(),
                         [&](const TensorSpec& s) { return removed.count(s.name) != 0; }),
          t.end());
  return static_cast<int>(removed.size());
}

}  // namespace banet::model
