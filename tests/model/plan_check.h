// Checks of a TensorPlan (host/model/tensor_plan.h) that both networks' graph tests share:
// the plan replayed against the layers, and its bytes by a formula of the test's own.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "host/model/graph.h"
#include "host/model/tensor_plan.h"

namespace banet::model {

// The channels of the tensor that holds `t`, written out here rather than taken from the
// planner: a volume of one channel holds its D slices as channels (host/tensor/volume.h).
inline int storedChannels(const TensorSpec& t) {
  return t.channels == 1 && t.depth > 1 ? t.depth : t.channels;
}

// The lanes of a block of `t` with a config of channel block cb: a narrow tensor (the
// images, the disparity) takes 4 whatever the cb.
inline int tensorBlock(const TensorSpec& t, int cb) {
  return t.narrow && cb > 4 ? 4 : cb;
}

// fp32 bytes of a tensor `t` at a padded H×W with channel block cb, as a formula of the
// test's own (not tensorElements()): channel blocks × slices × pixels.
inline double tensorBytes(const TensorSpec& t, int h, int w, int cb) {
  const int slices = storedChannels(t) == t.channels ? t.depth : 1;
  const int block = tensorBlock(t, cb);
  return 4.0 * ((storedChannels(t) + block - 1) / block * block) * slices * (h / t.scale) *
         (w / t.scale);
}

inline double plannedBytes(const Graph& g, const TensorPlan& plan, int h, int w, int cb) {
  double planned = 0;
  for (int t : plan.slot_tensor) planned += tensorBytes(g.tensors[t], h, w, cb);
  return planned;
}

// Replays the layers against a plan: a slot holds one tensor at a time, from its first
// write to its last read; a kept tensor's slot holds only it; a tensor fits its slot (the
// slot's first tensor is its largest) and shares it with another shape only where the
// rules allow (buffer storage), a partial block then zeroed before its first write (but the
// graph inputs, whose writer writes whole blocks).
inline void expectValidPlan(const Graph& g, const TensorPlan& plan, const PlanRules& rules,
                            const std::set<std::string>& keep) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < g.tensors.size(); ++i) index[g.tensors[i].name] = static_cast<int>(i);
  const auto sameShape = [](const TensorSpec& a, const TensorSpec& b) {
    return a.channels == b.channels && a.scale == b.scale && a.depth == b.depth &&
           a.narrow == b.narrow;
  };
  std::vector<std::vector<int>> members(plan.slot_tensor.size());
  for (std::size_t t = 0; t < g.tensors.size(); ++t) members.at(plan.slot_of.at(t)).push_back(t);
  std::vector<int> holder(plan.slot_tensor.size(), -1);
  auto use = [&](const std::string& name, bool write) {
    const int t = index.at(name), s = plan.slot_of.at(t);
    const TensorSpec& owner = g.tensors[plan.slot_tensor[s]];
    const TensorSpec& tensor = g.tensors[t];
    if (!sameShape(owner, tensor)) {
      EXPECT_TRUE(rules.across_shapes) << name << " shares " << owner.name;
    }
    const bool input = name == g.left_input || name == g.right_input;
    const bool partial = storedChannels(tensor) % tensorBlock(tensor, rules.cb) != 0;
    bool mixed = false;
    for (int m : members[s]) mixed = mixed || !sameShape(g.tensors[m], tensor);
    EXPECT_EQ(plan.zero_first.at(t), partial && mixed && !input) << name;
    if (partial && !mixed && !input) {
      EXPECT_TRUE(plan.needs_zeroed_allocation.at(s)) << name << " relies on zeroed memory";
    }
    EXPECT_LE(relativeSize(tensor, rules.cb), relativeSize(owner, rules.cb)) << name;
    if (write && holder[s] != t) {
      EXPECT_TRUE(holder[s] < 0 || !plan.kept[holder[s]])
          << name << " overwrites kept " << g.tensors[holder[s]].name;
      holder[s] = t;
    }
    EXPECT_EQ(holder[s], t) << name << " was overwritten by " << g.tensors[holder[s]].name;
  };
  // The executor writes each graph input just before its first reader.
  const int left_written = firstReader(g, g.left_input),
            right_written = firstReader(g, g.right_input);
  for (int li = 0; li < static_cast<int>(g.layers.size()); ++li) {
    const LayerSpec& l = g.layers[li];
    SCOPED_TRACE(l.name);
    if (li == left_written) use(g.left_input, true);
    if (li == right_written) use(g.right_input, true);
    for (const auto& in : l.inputs) use(in, false);
    if (!l.residual.empty()) use(l.residual, false);
    for (const auto& out : l.outputs) {
      for (const auto& in : l.inputs)  // never an input's slot (the ops reject aliasing)
        EXPECT_NE(plan.slot_of[index.at(out)], plan.slot_of[index.at(in)]) << out << " " << in;
      use(out, true);
    }
  }
  // A slot relies on a zeroed allocation only for a partial block that is not zeroed first.
  for (std::size_t s = 0; s < members.size(); ++s) {
    bool relies = false;
    for (int m : members[s]) {
      const TensorSpec& t = g.tensors[m];
      const bool input = t.name == g.left_input || t.name == g.right_input;
      relies = relies ||
               (storedChannels(t) % tensorBlock(t, rules.cb) != 0 && !input && !plan.zero_first[m]);
    }
    EXPECT_EQ(plan.needs_zeroed_allocation.at(s), relies) << "slot " << s;
  }
  for (const auto& name : keep) use(name, false);  // still there after the pass
  use(g.output, false);                            // the output too, the last written
}

// Replays a pass against an arena plan (planArena): a write takes the item's bytes, and a
// read must find them written by no other item since the item's first write. The steps are
// the executor's: before a graph input's first reader, its staging written and read by the
// conversion that writes the input; each layer reads its inputs and residual, then writes
// its outputs (never in their bytes: the ops reject aliasing); after the last layer the
// crop reads the output into the plane, which is read back; kept tensors and the output
// are read after the pass. A partial block (but an input's) is zeroed first exactly where
// another item uses its bytes.
inline void expectValidArena(const Graph& g, const ArenaPlan& plan, int cb,
                             const std::set<std::string>& keep) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < g.tensors.size(); ++i) index[g.tensors[i].name] = static_cast<int>(i);
  const int items = static_cast<int>(plan.items.size());
  ASSERT_EQ(items, static_cast<int>(g.tensors.size()) + 3);
  const auto overlap = [&](int a, int b) { return bytesOverlap(plan.items, plan.placement, a, b); };
  const auto name = [&](int item) {
    if (item < static_cast<int>(g.tensors.size())) return g.tensors[item].name;
    return std::string(item == static_cast<int>(plan.planeItem()) ? "the crop's plane"
                                                                  : "a staging buffer");
  };
  std::vector<long> first_write(items, -1);
  std::vector<std::pair<long, int>> writes;
  long step = 0;
  const auto write = [&](int item) {
    ++step;
    if (first_write[item] < 0) first_write[item] = step;
    writes.emplace_back(step, item);
  };
  const auto read = [&](int item) {
    ASSERT_GE(first_write[item], 0) << name(item) << " read before it is written";
    for (const auto& [when, other] : writes)
      if (when > first_write[item] && other != item && overlap(item, other))
        ADD_FAILURE() << name(item) << " overwritten by " << name(other) << " before its read";
  };
  const int left = index.at(g.left_input), right = index.at(g.right_input);
  for (int l = 0; l < static_cast<int>(g.layers.size()); ++l) {
    const LayerSpec& layer = g.layers[l];
    SCOPED_TRACE(layer.name);
    for (const auto& [input, staging] : {std::pair<int, bool>{left, true}, {right, false}}) {
      if (std::find(layer.inputs.begin(), layer.inputs.end(), g.tensors[input].name) ==
              layer.inputs.end() ||
          first_write[input] >= 0)
        continue;
      write(static_cast<int>(plan.stagingItem(staging)));
      read(static_cast<int>(plan.stagingItem(staging)));
      write(input);
    }
    for (const auto& in : layer.inputs) read(index.at(in));
    if (!layer.residual.empty()) read(index.at(layer.residual));
    for (const auto& out : layer.outputs) {
      for (const auto& in : layer.inputs) EXPECT_FALSE(overlap(index.at(out), index.at(in))) << out;
      write(index.at(out));
    }
  }
  read(index.at(g.output));
  write(static_cast<int>(plan.planeItem()));
  read(static_cast<int>(plan.planeItem()));
  for (const auto& k : keep) read(index.at(k));
  read(index.at(g.output));

  for (int t = 0; t < static_cast<int>(g.tensors.size()); ++t) {
    const TensorSpec& spec = g.tensors[t];
    const bool partial =
        storedChannels(spec) % tensorBlock(spec, cb) != 0 && t != left && t != right;
    bool shared = false;
    for (int other = 0; other < items; ++other)
      shared = shared || (other != t && overlap(t, other));
    EXPECT_EQ(plan.zero_first.at(t), partial && shared) << spec.name;
    EXPECT_EQ(plan.needs_zeroed_bytes.at(t), partial && !shared) << spec.name;
  }
}

// Every graph tensor's bytes at a padded size with channel block cb, in fp32, as the
// executor allocates them (tensorElements).
inline std::vector<std::uint64_t> fp32TensorBytes(const Graph& g, int h, int w, int cb) {
  std::vector<std::uint64_t> bytes;
  for (const TensorSpec& t : g.tensors) bytes.push_back(4 * tensorElements(t, cb, h, w));
  return bytes;
}

}  // namespace banet::model
