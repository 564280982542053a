#include "host/model/tensor_plan.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

namespace banet::model {

TensorPlan planTensors(const Graph& graph, const std::set<std::string>& keep, bool keep_all) {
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

  TensorPlan plan;
  plan.slot_of.assign(n, -1);
  plan.kept.assign(n, false);
  for (int i = 0; i < n; ++i) {
    const std::string& name = graph.tensors[i].name;
    plan.kept[i] = keep_all || keep.count(name) != 0 || name == graph.output ||
                   name == graph.left_input || name == graph.right_input;
    if (plan.kept[i]) last[i] = kForever;
  }

  // Greedy in order of first write: reuse a free slot of the same shape, else a new one.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return first[a] < first[b]; });
  std::vector<int> slot_free_after;  // last use of the slot's current tensor
  for (int i : order) {
    const TensorSpec& t = graph.tensors[i];
    int slot = -1;
    for (int s = 0; s < static_cast<int>(slot_free_after.size()) && !plan.kept[i]; ++s) {
      const TensorSpec& other = graph.tensors[plan.slot_tensor[s]];
      if (other.channels == t.channels && other.scale == t.scale && slot_free_after[s] < first[i]) {
        slot = s;
        break;
      }
    }
    if (slot < 0) {
      slot = static_cast<int>(slot_free_after.size());
      slot_free_after.push_back(0);
      plan.slot_tensor.push_back(i);
    }
    plan.slot_of[i] = slot;
    slot_free_after[slot] = last[i];
  }
  return plan;
}

}  // namespace banet::model
