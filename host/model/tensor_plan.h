// Memory plan of a Graph: which device allocation (slot) each graph tensor lives in.
// Tensors whose lifetimes do not overlap share a slot, so a forward pass at 544×960 needs a
// fraction of the memory of one buffer per tensor. Kept tensors (those tests and debugging
// read) get slots of their own; the output lives to the end of the pass.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "host/model/arena_plan.h"
#include "host/model/graph.h"

namespace banet::model {

struct TensorPlan {
  std::vector<int> slot_of;      // per graph tensor: its slot
  std::vector<int> slot_tensor;  // per slot: its largest graph tensor (its allocation's shape)
  std::vector<bool> kept;        // per graph tensor: whether it has a slot of its own
  // Per graph tensor: its bytes are zeroed before its first writer (a partial channel block
  // in a slot shared with another shape, whose bytes would be its padding lanes).
  std::vector<bool> zero_first;
  // Per slot: whether a tensor of it relies on the allocation's zeros (a partial block that
  // is not zeroed first: in a slot of its own shape only, or kept). Any other slot's bytes
  // are written before they are read (NetworkOptions::poison_memory tests that).
  std::vector<bool> needs_zeroed_allocation;
};

struct PlanRules {
  // Channel block of the storage: a tensor holds ceil(C / cb) blocks of cb lanes.
  int cb = 4;
  // Whether tensors of different shapes may share a slot's memory (buffer storage: a
  // tensor is a view of the first bytes of its slot). The padding lanes of a partial block
  // must read as zero and most kernels do not write them, so such a tensor in a slot with
  // another shape is marked zero_first. Image storage shares by shape only.
  bool across_shapes = false;
};

// When each graph tensor is live, in layer indices, both inclusive: from the layer that
// first writes it to the last that reads it (one nobody reads, an optional output, through
// its writer), so a layer's output never shares memory with its inputs or its residual. A
// graph input from its first reader, just before which the executor writes it. The output
// to passEnd(graph) (after the last layer: the crop reads it), and the tensors named in
// `keep` (every one with `keep_all`) from before the first layer to passEnd: read after
// the pass, they share with nothing.
std::vector<Lifetime> tensorLifetimes(const Graph& graph, const std::set<std::string>& keep,
                                      bool keep_all);
inline int passEnd(const Graph& graph) {
  return static_cast<int>(graph.layers.size());
}
// The layer before which the executor writes a graph input: its first reader.
int firstReader(const Graph& graph, const std::string& tensor);

// Slots by tensorLifetimes: tensors share a slot only if their lifetimes are disjoint. The
// tensors named in `keep` (every tensor when `keep_all`) are never shared.
// Greedy by size (as TFLite's shared-object planner): the largest tensor first, each into
// the first slot it may share whose tensors' lifetimes are all disjoint from its own.
TensorPlan planTensors(const Graph& graph, const std::set<std::string>& keep, bool keep_all,
                       const PlanRules& rules = {});

// The memory plan of buffer storage at one padded size: the graph tensors, the two images'
// staging (their raw pixels, uploaded just before the conversion that reads them) and the
// crop's dense plane (written after the last layer, then read back) in one arena.
struct ArenaPlan {
  // Per graph tensor (by index), then the left and the right staging, then the plane.
  std::vector<ArenaItem> items;
  ArenaPlacement placement;
  // Per graph tensor with a partial channel block (whose padding lanes must read as zero and
  // most writers leave as they are): zeroed before its first writer where another item
  // uses its bytes too, else zero from the allocation (no one else writes them).
  std::vector<bool> zero_first;
  std::vector<bool> needs_zeroed_bytes;
  std::size_t stagingItem(bool left) const { return items.size() - (left ? 3 : 2); }
  std::size_t planeItem() const { return items.size() - 1; }
};
// `tensor_bytes`: per graph tensor, as allocated at the size; the staging and the plane
// take 4 bytes a padded pixel (the most a pixel format has; the crop's fp32).
ArenaPlan planArena(const Graph& graph, const std::vector<Lifetime>& life,
                    const std::vector<std::uint64_t>& tensor_bytes, int cb, int padded_h,
                    int padded_w, std::uint64_t alignment);

// The channel block a tensor is held in with a config of channel block `cb`: cb, or for a
// narrow tensor (TensorSpec::narrow) at most kNarrowBlock.
int blockOf(const TensorSpec& tensor, int cb);

// A tensor's size relative to the padded input's pixels: blocks × block × depth / scale²,
// its own block (blockOf).
double relativeSize(const TensorSpec& tensor, int cb);

// Elements of a tensor at a padded input size, as DeviceTensor allocates it: ceil(C / b)
// blocks of b = blockOf(tensor, cb) lanes at depth · (padded_h / scale) × (padded_w / scale).
std::uint64_t tensorElements(const TensorSpec& tensor, int cb, int padded_h, int padded_w);

}  // namespace banet::model
