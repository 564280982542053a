// Checks of a TensorPlan (host/model/tensor_plan.h) that both networks' graph tests share:
// the plan replayed against the layers, and its bytes by a formula of the test's own.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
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
  use(g.left_input, true);
  use(g.right_input, true);
  for (const auto& l : g.layers) {
    SCOPED_TRACE(l.name);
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

}  // namespace banet::model
