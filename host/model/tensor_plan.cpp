#include "host/model/tensor_plan.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "host/runtime/kernel_config.h"
#include "host/tensor/volume.h"

namespace banet::model {

namespace {

// The channels and slices of the DeviceTensor that holds a tensor (host/tensor/volume.h:
// a one-channel volume holds its slices as channels).
Shape storedPerPixel(const TensorSpec& tensor) {
  return VolumeShape{tensor.channels, tensor.depth, 1, 1}.planes();
}
int storedChannels(const TensorSpec& tensor) {
  return storedPerPixel(tensor).c;
}
int storedSlices(const TensorSpec& tensor) {
  return storedPerPixel(tensor).h;
}
int paddedStoredChannels(const TensorSpec& tensor, int cb) {
  const int block = blockOf(tensor, cb);
  return (storedChannels(tensor) + block - 1) / block * block;
}

}  // namespace

int blockOf(const TensorSpec& tensor, int cb) {
  return tensor.narrow ? std::min(cb, kNarrowBlock) : cb;
}

double relativeSize(const TensorSpec& tensor, int cb) {
  return paddedStoredChannels(tensor, cb) * static_cast<double>(storedSlices(tensor)) /
         (static_cast<double>(tensor.scale) * tensor.scale);
}

std::uint64_t tensorElements(const TensorSpec& tensor, int cb, int padded_h, int padded_w) {
  return static_cast<std::uint64_t>(paddedStoredChannels(tensor, cb)) *
         static_cast<std::uint64_t>(storedSlices(tensor)) *
         static_cast<std::uint64_t>(padded_h / tensor.scale) *
         static_cast<std::uint64_t>(padded_w / tensor.scale);
}

TensorPlan planTensors(const Graph& graph, const std::set<std::string>& keep, bool keep_all,
                       const PlanRules& rules) {
  const int n = static_cast<int>(graph.tensors.size());
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index[graph.tensors[i].name] = i;

  constexpr int kForever = std::numeric_limits<int>::max();
  std::vector<int> first(n, kForever), last(n, -1);
  first[index.at(graph.left_input)] = first[index.at(graph.right_input)] = -1;
  for (int l = 0; l < static_cast<int>(graph.layers.size()); ++l) {
    const LayerSpec& layer = graph.layers[l];
    for (const auto& out : layer.outputs) first[index.at(out)] = std::min(first[index.at(out)], l);
    for (const auto& in : layer.inputs) last[index.at(in)] = l;
    if (!layer.residual.empty()) last[index.at(layer.residual)] = l;
  }
  // A tensor no layer reads (an optional output, which the executor reads right after its
  // writer) still lives through its writer: it must not share an input's memory.
  for (int i = 0; i < n; ++i)
    if (first[i] != kForever) last[i] = std::max(last[i], first[i]);

  TensorPlan plan;
  plan.slot_of.assign(n, -1);
  plan.kept.assign(n, false);
  plan.zero_first.assign(n, false);
  for (int i = 0; i < n; ++i) {
    const std::string& name = graph.tensors[i].name;
    plan.kept[i] = keep_all || keep.count(name) != 0;
    // The output is written last and read after the pass (the crop), so it lives to the end:
    // it may share with tensors that died before it, and still holds the pass's result.
    if (plan.kept[i] || name == graph.output) last[i] = kForever;
  }

  std::vector<double> size(n);
  for (int i = 0; i < n; ++i) size[i] = relativeSize(graph.tensors[i], rules.cb);
  const auto wholeBlocks = [&](int t) {
    return storedChannels(graph.tensors[t]) % blockOf(graph.tensors[t], rules.cb) == 0;
  };
  // The graph inputs' writer (ops::ImageInput) writes whole blocks, its padding lanes zero.
  const auto writesPadding = [&](int t) {
    return graph.tensors[t].name == graph.left_input || graph.tensors[t].name == graph.right_input;
  };
  const auto sameShape = [&](int a, int b) {
    return graph.tensors[a].channels == graph.tensors[b].channels &&
           graph.tensors[a].scale == graph.tensors[b].scale &&
           graph.tensors[a].depth == graph.tensors[b].depth &&
           graph.tensors[a].narrow == graph.tensors[b].narrow;
  };
  // Largest first; among equals, in order of first write (stable and deterministic).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (size[a] != size[b]) return size[a] > size[b];
    return first[a] < first[b];
  });
  std::vector<std::vector<int>> members;  // per slot: its tensors
  for (int t : order) {
    int slot = -1;
    for (int s = 0; s < static_cast<int>(members.size()) && !plan.kept[t] && slot < 0; ++s) {
      const int owner = plan.slot_tensor[s];
      if (plan.kept[owner]) continue;
      if (!sameShape(owner, t) && !rules.across_shapes) continue;
      const bool disjoint = std::all_of(members[s].begin(), members[s].end(), [&](int m) {
        return last[m] < first[t] || last[t] < first[m];
      });
      if (disjoint) slot = s;
    }
    if (slot < 0) {
      slot = static_cast<int>(members.size());
      members.emplace_back();
      plan.slot_tensor.push_back(t);  // the first, so the largest of the slot
    }
    members[slot].push_back(t);
    plan.slot_of[t] = slot;
  }
  // A partial block's padding lanes must read as zero, and most writers leave them as they
  // are: in a slot that a tensor of another shape also uses, they are zeroed first.
  plan.needs_zeroed_allocation.assign(members.size(), false);
  for (int t = 0; t < n; ++t) {
    if (wholeBlocks(t) || writesPadding(t)) continue;
    const std::vector<int>& mates = members[plan.slot_of[t]];
    plan.zero_first[t] =
        std::any_of(mates.begin(), mates.end(), [&](int m) { return !sameShape(m, t); });
    if (!plan.zero_first[t]) plan.needs_zeroed_allocation[plan.slot_of[t]] = true;
  }
  return plan;
}

}  // namespace banet::model
