// Memory plan of a Graph: which device tensor (slot) each graph tensor lives in. Tensors of
// one shape whose lifetimes do not overlap share a slot, so a forward pass at 544×960 needs
// a fraction of the memory of one buffer per tensor. Kept tensors (inputs, the output, the
// tensors tests and debugging read) get slots of their own.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "host/model/banet2d_graph.h"

namespace banet::model {

struct TensorPlan {
  std::vector<int> slot_of;      // per graph tensor: its slot
  std::vector<int> slot_tensor;  // per slot: the first graph tensor in it (gives its shape)
  std::vector<bool> kept;        // per graph tensor: whether it has a slot of its own
};

// A tensor is live from the layer that first writes it (before the first layer for the
// graph inputs) to the last layer that reads it, inclusive, so a layer's output never
// shares a slot with one of its inputs or its residual. The graph output and the tensors
// named in `keep` (every tensor when `keep_all`) are never shared.
TensorPlan planTensors(const Graph& graph, const std::set<std::string>& keep, bool keep_all);

}  // namespace banet::model
