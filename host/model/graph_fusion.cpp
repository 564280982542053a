#include "host/model/graph_fusion.h"

#include <algorithm>
#include <map>
#include <vector>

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

// Replaces each pair of consecutive layers (a, b) where b reads a's one output, which no
// other layer reads and which is neither kept nor a graph input or output, a has no
// residual or channel offset, and fusable(a, b), by fuse(a, b); removes a's output from
// graph.tensors. Returns how many pairs it fused.
template <typename Fusable, typename Fuse>
int fusePairs(Graph& graph, const std::set<std::string>& keep, Fusable fusable, Fuse fuse) {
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
    const LayerSpec& a = graph.layers[i];
    const LayerSpec* b = i + 1 < graph.layers.size() ? &graph.layers[i + 1] : nullptr;
    const bool pair = b != nullptr && a.outputs.size() == 1 && a.residual.empty() &&
                      a.out_offset == 0 && readers[a.outputs[0]] == 1 &&
                      keep.count(a.outputs[0]) == 0 && outputs.count(a.outputs[0]) == 0 &&
                      std::count(b->inputs.begin(), b->inputs.end(), a.outputs[0]) == 1;
    if (!pair || !fusable(a, *b)) {
      layers.push_back(a);
      continue;
    }
    removed.insert(a.outputs[0]);
    layers.push_back(fuse(a, *b));
    ++i;  // b is part of the fused layer
  }
  graph.layers = std::move(layers);
  auto& t = graph.tensors;
  t.erase(std::remove_if(t.begin(), t.end(),
                         [&](const TensorSpec& s) { return removed.count(s.name) != 0; }),
          t.end());
  return static_cast<int>(removed.size());
}

}  // namespace

int fuseExpansions(Graph& graph, ExpandFusion fusion, const std::set<std::string>& keep) {
  if (fusion == ExpandFusion::kNone) return 0;
  return fusePairs(
      graph, keep,
      [&](const LayerSpec& e, const LayerSpec& d) {
        return e.kind == LayerKind::kPointwise && d.kind == LayerKind::kDepthwise &&
               d.inputs.size() == 1 && chosen(fusion, e, d);
      },
      [](const LayerSpec& e, const LayerSpec& d) {
        LayerSpec fused = d;
        fused.kind = LayerKind::kExpandDepthwise;
        fused.inputs = e.inputs;
        fused.cin = e.cin;
        fused.fused_before = {e};
        return fused;
      });
}

int fuseProjections(Graph& graph, const std::set<std::string>& keep,
                    const ProjectionChoice& chosen) {
  return fusePairs(
      graph, keep,
      [&](const LayerSpec& d, const LayerSpec& p) {
        return d.kind == LayerKind::kDepthwise && p.kind == LayerKind::kPointwise &&
               d.inputs.size() == 1 && p.inputs.size() == 1 && d.depth == 1 && d.out_depth == 1 &&
               p.depth == 1 && p.cin == d.cout && chosen(d, p);
      },
      [](const LayerSpec& d, const LayerSpec& p) {
        LayerSpec fused = p;
        fused.kind = LayerKind::kDepthwiseProject;
        fused.inputs = d.inputs;
        fused.fused_before = {d};
        return fused;
      });
}

int fuseUpsamplingHead(Graph& graph, const std::set<std::string>& keep) {
  return fusePairs(
      graph, keep,
      [](const LayerSpec& d, const LayerSpec& u) {
        return d.kind == LayerKind::kDeconv && u.kind == LayerKind::kUpsample && d.ksize == 4 &&
               d.cout == 9 && d.act == ops::Activation::kNone && u.inputs.size() == 2 &&
               u.inputs[1] == d.outputs[0];
      },
      [](const LayerSpec& d, const LayerSpec& u) {
        LayerSpec fused = d;
        fused.kind = LayerKind::kDeconvUpsample;
        fused.inputs = {d.inputs.at(0), u.inputs[0]};
        fused.outputs = u.outputs;
        return fused;
      });
}

}  // namespace banet::model
