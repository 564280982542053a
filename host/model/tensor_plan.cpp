#include "host/model/tensor_plan.h"

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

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

std::vector<Lifetime> tensorLifetimes(const Graph& graph, const std::set<std::string>& keep,
                                      bool keep_all) {
  const int n = static_cast<int>(graph.tensors.size());
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index[graph.tensors[i].name] = i;
  constexpr int kUnwritten = std::numeric_limits<int>::max();
  std::vector<Lifetime> life(n, Lifetime{kUnwritten, -1});
  for (int l = 0; l < static_cast<int>(graph.layers.size()); ++l) {
    const LayerSpec& layer = graph.layers[l];
    for (const auto& out : layer.outputs) {
      Lifetime& t = life[index.at(out)];
      t.first = std::min(t.first, l);
    }
    for (const auto& in : layer.inputs) life[index.at(in)].last = l;
    if (!layer.residual.empty()) life[index.at(layer.residual)].last = l;
  }
  for (const std::string* input : {&graph.left_input, &graph.right_input})
    life[index.at(*input)].first = firstReader(graph, *input);
  // A tensor no layer reads (an optional output, which the executor reads right after its
  // writer) still lives through its writer: it must not share an input's memory.
  for (Lifetime& t : life)
    if (t.first != kUnwritten) t.last = std::max(t.last, t.first);
  for (int i = 0; i < n; ++i) {
    const std::string& name = graph.tensors[i].name;
    if (keep_all || keep.count(name) != 0) life[i] = Lifetime{-1, passEnd(graph)};
    if (name == graph.output) life[i].last = passEnd(graph);
  }
  return life;
}

int firstReader(const Graph& graph, const std::string& tensor) {
  for (int l = 0; l < static_cast<int>(graph.layers.size()); ++l) {
    const LayerSpec& layer = graph.layers[l];
    if (std::find(layer.inputs.begin(), layer.inputs.end(), tensor) != layer.inputs.end() ||
        layer.residual == tensor)
      return l;
  }
  throw std::logic_error("no layer reads the graph tensor " + tensor);
}

TensorPlan planTensors(const Graph& graph, const std::set<std::string>& keep, bool keep_all,
                       const PlanRules& rules) {
  const int n = static_cast<int>(graph.tensors.size());
  const std::vector<Lifetime> life = tensorLifetimes(graph, keep, keep_all);

  TensorPlan plan;
  plan.slot_of.assign(n, -1);
  plan.kept.assign(n, false);
  plan.zero_first.assign(n, false);
  for (int i = 0; i < n; ++i) plan.kept[i] = keep_all || keep.count(graph.tensors[i].name) != 0;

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
    return life[a].first < life[b].first;
  });
  std::vector<std::vector<int>> members;  // per slot: its tensors
  for (int t : order) {
    int slot = -1;
    for (int s = 0; s < static_cast<int>(members.size()) && !plan.kept[t] && slot < 0; ++s) {
      const int owner = plan.slot_tensor[s];
      if (plan.kept[owner]) continue;
      if (!sameShape(owner, t) && !rules.across_shapes) continue;
      const bool disjoint = std::all_of(members[s].begin(), members[s].end(),
                                        [&](int m) { return !life[m].overlaps(life[t]); });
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

ArenaPlan planArena(const Graph& graph, const std::vector<Lifetime>& life,
                    const std::vector<std::uint64_t>& tensor_bytes, int cb, int padded_h,
                    int padded_w, std::uint64_t alignment) {
  const int n = static_cast<int>(graph.tensors.size());
  ArenaPlan plan;
  for (int i = 0; i < n; ++i) {
    if (life[i].first > life[i].last)
      throw std::logic_error("planArena: the graph tensor " + graph.tensors[i].name +
                             " is never written");
    plan.items.push_back(ArenaItem{tensor_bytes.at(i), life[i]});
  }
  const std::uint64_t pixel_plane = 4ull * static_cast<std::uint64_t>(padded_h) * padded_w;
  for (const std::string* input : {&graph.left_input, &graph.right_input}) {
    const int written = firstReader(graph, *input);
    plan.items.push_back(ArenaItem{pixel_plane, Lifetime{written, written}});
  }
  plan.items.push_back(ArenaItem{pixel_plane, Lifetime{passEnd(graph), passEnd(graph)}});
  plan.placement = placeInArena(plan.items, alignment);

  plan.zero_first.assign(n, false);
  plan.needs_zeroed_bytes.assign(n, false);
  for (int t = 0; t < n; ++t) {
    const TensorSpec& spec = graph.tensors[t];
    const bool input = spec.name == graph.left_input || spec.name == graph.right_input;
    if (storedChannels(spec) % blockOf(spec, cb) == 0 || input) continue;
    bool shared = false;
    for (int other = 0; other < static_cast<int>(plan.items.size()) && !shared; ++other)
      shared = other != t && bytesOverlap(plan.items, plan.placement, t, other);
    plan.zero_first[t] = shared;
    plan.needs_zeroed_bytes[t] = !shared;
  }
  return plan;
}

}  // namespace banet::model
