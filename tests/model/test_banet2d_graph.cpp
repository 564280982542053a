// Tests of the BANet-2D layer list (host/model/banet2d_graph.cpp) without a device: it
// reads exactly the authors' key set with their shapes, runs in a valid order, and every
// tensor's channels are written exactly once.
#include "host/model/banet2d_graph.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <set>

#include "host/model/graph_fusion.h"
#include "host/model/layer_ops.h"
#include "host/model/tensor_plan.h"

namespace banet::model {
namespace {

TEST(Banet2dGraph, ReadsExactlyTheCheckpointKeysAndShapes) {
  const auto file = SafeTensors::fromFile(std::string(BANET_TEST_DATA_DIR) +
                                          "/banet2d_fixture_weights.safetensors");
  const auto keys = expectedWeights(buildBanet2dGraph(48));
  EXPECT_EQ(keys.size(), 1079u);  // tools/README.md: the spec without num_batches_tracked
  EXPECT_EQ(keys.size(), file.tensors().size());
  for (const auto& t : file.tensors()) {
    const auto it = keys.find(t.name);
    ASSERT_NE(it, keys.end()) << t.name << " is not read by any layer";
    EXPECT_EQ(it->second, t.shape) << t.name;
  }
}

TEST(Banet2dGraph, EveryTensorIsWrittenOnceBeforeItIsRead) {
  const Graph g = buildBanet2dGraph(48);
  std::map<std::string, std::vector<int>> written;  // per tensor: write count per channel
  for (const auto& t : g.tensors) written[t.name].assign(static_cast<std::size_t>(t.channels), 0);
  auto complete = [&](const std::string& name) {
    for (int n : written.at(name))
      if (n != 1) return false;
    return true;
  };
  for (int c = 0; c < 3; ++c) written[g.left_input][c] = written[g.right_input][c] = 1;

  std::set<std::string> names;
  for (const auto& l : g.layers) {
    SCOPED_TRACE(l.name);
    EXPECT_TRUE(names.insert(l.name).second) << "layer name used twice";
    for (const auto& in : l.inputs) EXPECT_TRUE(complete(in)) << in << " read before written";
    if (!l.residual.empty()) {
      EXPECT_TRUE(complete(l.residual));
    }
    for (const auto& out : l.outputs)
      for (int c = l.out_offset; c < l.out_offset + l.cout; ++c) ++written.at(out).at(c);
  }
  for (const auto& t : g.tensors) EXPECT_TRUE(complete(t.name)) << t.name;
  EXPECT_EQ(g.output, "disp_padded");
}

TEST(Banet2dGraph, HasTheExpectedLayers) {
  const Graph g = buildBanet2dGraph(48);
  std::map<LayerKind, int> count;
  for (const auto& l : g.layers) ++count[l.kind];
  // 2 images × 16 backbone depthwise convs, 2 branches × 22 MV2 blocks.
  EXPECT_EQ(count[LayerKind::kDepthwise], 2 * 16 + 2 * 22);
  // Per image 3 BasicDeconvs, per branch conv5 and conv6, then spx_2.deconv and spx.0.
  EXPECT_EQ(count[LayerKind::kDeconv], 2 * 3 + 2 * 2 + 2);
  EXPECT_EQ(count[LayerKind::kCorrelation], 1);
  EXPECT_EQ(count[LayerKind::kMultiply], 2 * 3);  // three image guides per branch
  // Copies of skips into concats (x16, x8, x4 per image, S2) and the two attention resizes.
  EXPECT_EQ(count[LayerKind::kResize], 2 * 3 + 1 + 2);
  EXPECT_EQ(g.tensor("f4_left").channels, 64);
  EXPECT_EQ(g.tensor("f16_left").scale, 16);
  EXPECT_EQ(g.tensor("up_logits").channels, 9);
}

TEST(Banet2dGraph, DisparityCountIsAParameter) {
  const Graph g = buildBanet2dGraph(40);
  EXPECT_EQ(g.tensor("corr").channels, 40);
  EXPECT_EQ(g.tensor("agg0").channels, 40);
  const auto keys = expectedWeights(g);
  EXPECT_EQ(keys.at("cost_stem.conv.weight"), (TensorShape{32, 40, 3, 3}));
  EXPECT_EQ(keys.at("cost_agg1.conv_final.weight"), (TensorShape{40, 32, 1, 1}));
}

// fp32 bytes of a tensor `t` at a padded H×W with channel block cb, written out here rather
// than taken from tensorElements(): the test's own reference for the planner's totals.
double tensorBytes(const TensorSpec& t, int h, int w, int cb) {
  return 4.0 * ((t.channels + cb - 1) / cb * cb) * (h / t.scale) * (w / t.scale);
}

// Replays the layers against a plan: a slot holds one tensor at a time, from its first
// write to its last read; a kept tensor's slot holds only it; a tensor fits its slot (the
// slot's first tensor is its largest) and shares it with another shape only where the
// rules allow: whole blocks on both sides, buffer storage.
void expectValidPlan(const Graph& g, const TensorPlan& plan, const PlanRules& rules,
                     const std::set<std::string>& keep) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < g.tensors.size(); ++i) index[g.tensors[i].name] = static_cast<int>(i);
  std::vector<int> holder(plan.slot_tensor.size(), -1);
  auto use = [&](const std::string& name, bool write) {
    const int t = index.at(name), s = plan.slot_of.at(t);
    const TensorSpec& owner = g.tensors[plan.slot_tensor[s]];
    const TensorSpec& tensor = g.tensors[t];
    const bool same_shape = owner.channels == tensor.channels && owner.scale == tensor.scale;
    if (!same_shape) {
      EXPECT_TRUE(rules.across_shapes) << name << " shares " << owner.name;
      EXPECT_EQ(tensor.channels % rules.cb, 0) << name << " has padding lanes";
      EXPECT_EQ(owner.channels % rules.cb, 0) << owner.name << " has padding lanes";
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
  for (const auto& name : keep) use(name, false);  // still there after the pass
  use(g.output, false);
}

double plannedBytes(const Graph& g, const TensorPlan& plan, int cb) {
  double planned = 0;
  for (int t : plan.slot_tensor) planned += tensorBytes(g.tensors[t], 544, 960, cb);
  return planned;
}

// tensorElements (what Network allocates, checks against the device and reports) against
// the formula above, for every tensor of the graph in each channel block.
TEST(Banet2dGraph, TensorElementsAreBlocksTimesPixels) {
  const Graph g = buildBanet2dGraph(48);
  for (int cb : {4, 8, 16})
    for (const auto& t : g.tensors)
      EXPECT_EQ(4.0 * static_cast<double>(tensorElements(t, cb, 544, 960)),
                tensorBytes(t, 544, 960, cb))
          << t.name << " cb " << cb;
  EXPECT_EQ(tensorElements(TensorSpec{"nine", 9, 4}, 8, 64, 96), 16u * 16 * 24);
}

TEST(Banet2dGraph, TensorPlanSharesOnlyDisjointLifetimes) {
  const Graph g = buildBanet2dGraph(48);
  const std::set<std::string> keep = {"f4_left", "corr", "d0"};
  double all = 0;
  for (const auto& t : g.tensors) all += tensorBytes(t, 544, 960, 8);
  const PlanRules by_shape{8, false}, across{8, true}, images{4, false};
  const TensorPlan shape_plan = planTensors(g, keep, false, by_shape);
  const TensorPlan across_plan = planTensors(g, keep, false, across);
  {
    SCOPED_TRACE("by shape");
    expectValidPlan(g, shape_plan, by_shape, keep);
  }
  {
    SCOPED_TRACE("across shapes");
    expectValidPlan(g, across_plan, across, keep);
  }
  {
    SCOPED_TRACE("image storage, cb 4");
    expectValidPlan(g, planTensors(g, keep, false, images), images, keep);
  }
  const double shape_bytes = plannedBytes(g, shape_plan, 8);
  const double across_bytes = plannedBytes(g, across_plan, 8);
  std::cout << "[plan] 544x960 f32_cb8: " << g.tensors.size() << " tensors; by shape "
            << shape_plan.slot_tensor.size() << " slots, " << shape_bytes / 1e6
            << " MB; across shapes " << across_plan.slot_tensor.size() << " slots, "
            << across_bytes / 1e6 << " MB (one buffer per tensor: " << all / 1e6 << " MB)\n";
  // Regression guards on the planner, not tolerances: measured 0.24 and 0.46 (2026-12-19).
  EXPECT_LT(shape_bytes, 0.25 * all);
  EXPECT_LT(across_bytes, 0.5 * shape_bytes);

  const TensorPlan every = planTensors(g, {}, true, across);
  EXPECT_EQ(every.slot_tensor.size(), g.tensors.size());
}

// What the expansion fusion (graph_fusion.h) saves in planned tensor memory, on plans that
// replay validly, at 544×960 f32 cb8 with buffer storage.
TEST(Banet2dGraph, FusedPlansAreValidAndSmaller) {
  const std::set<std::string> keep = {"f4_left", "corr", "d0"};
  const PlanRules across{8, true};
  std::map<ExpandFusion, double> bytes;
  for (ExpandFusion f :
       {ExpandFusion::kNone, ExpandFusion::kAuto, ExpandFusion::kStrided, ExpandFusion::kAll}) {
    SCOPED_TRACE(expandFusionName(f));
    Graph g = buildBanet2dGraph(48);
    fuseExpansions(g, f, keep);
    const TensorPlan plan = planTensors(g, keep, false, across);
    expectValidPlan(g, plan, across, keep);
    bytes[f] = plannedBytes(g, plan, 8);
    std::cout << "[plan] 544x960 f32_cb8 fusion " << expandFusionName(f) << ": " << bytes[f] / 1e6
              << " MB of tensors in " << plan.slot_tensor.size() << " slots\n";
  }
  // The auto set includes the largest tensor of the pass (fnet.block1.0's expansion, 96
  // channels at 1/2 resolution): fusing it must lower the total, fusing more not raise it.
  EXPECT_LT(bytes[ExpandFusion::kAuto], bytes[ExpandFusion::kNone]);
  EXPECT_LE(bytes[ExpandFusion::kStrided], bytes[ExpandFusion::kAuto]);
  EXPECT_LE(bytes[ExpandFusion::kAll], bytes[ExpandFusion::kStrided]);
}

// A partial block (9 channels in blocks of 8) keeps its padding lanes zero only in a slot
// of its own shape; whole blocks of different shapes share.
TEST(Banet2dGraph, TensorPlanSharesAcrossShapesOnlyWholeBlocks) {
  Graph g;
  g.left_input = "l";
  g.right_input = "r";
  g.output = "out";
  g.tensors = {{"l", 8, 1}, {"r", 8, 1}, {"a", 16, 1}, {"b", 8, 1},
               {"c", 9, 1}, {"d", 8, 1}, {"out", 8, 1}};
  auto layer = [](std::string name, std::vector<std::string> in, std::string out) {
    LayerSpec l;
    l.name = std::move(name);
    l.inputs = std::move(in);
    l.outputs = {std::move(out)};
    return l;
  };
  // a (16) dies at layer 1, so b (8) and then c (9) could reuse its memory; d too.
  g.layers = {layer("0", {"l", "r"}, "a"), layer("1", {"a"}, "b"), layer("2", {"b"}, "c"),
              layer("3", {"c"}, "d"), layer("4", {"d"}, "out")};
  const TensorPlan plan = planTensors(g, {}, false, PlanRules{8, true});
  const auto slot = [&](int t) { return plan.slot_of[t]; };
  EXPECT_NE(slot(4 /*c*/), slot(2 /*a*/)) << "a partial block shared another shape's memory";
  EXPECT_EQ(slot(5 /*d*/), slot(2 /*a*/)) << "whole blocks of another shape did not share";
  const TensorPlan by_shape = planTensors(g, {}, false, PlanRules{8, false});
  EXPECT_NE(by_shape.slot_of[5], by_shape.slot_of[2]);
}

}  // namespace
}  // namespace banet::model
