// Tests of the BANet-3D layer list (host/model/banet3d_graph.cpp) without a device: it reads
// exactly the authors' key set with their shapes (the fixture weights of
// tools/make_fixtures_3d.py), runs in a valid order with every tensor written once, its
// volumes have the depths of docs/banet3d.md, each layer declares its stage, and its memory
// plan replays validly within the 256 MB at 960×544 in fp32.
#include "host/model/banet3d_graph.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "host/model/layer_ops.h"
#include "host/model/safetensors.h"
#include "host/model/tensor_plan.h"
#include "tests/model/optional_outputs_check.h"
#include "tests/model/plan_check.h"

namespace banet::model {
namespace {

TEST(Banet3dGraph, ReadsExactlyTheCheckpointKeysAndShapes) {
  const auto file = SafeTensors::fromFile(std::string(BANET_TEST_DATA_DIR) +
                                          "/banet3d_fixture_weights.safetensors");
  const auto keys = expectedWeights(buildBanet3dGraph(48));
  EXPECT_EQ(keys.size(), 588u);  // banet3d_ref.py --self-test: keys without num_batches_tracked
  EXPECT_EQ(keys.size(), file.tensors().size());
  for (const auto& t : file.tensors()) {
    const auto it = keys.find(t.name);
    ASSERT_NE(it, keys.end()) << t.name << " is not read by any layer";
    EXPECT_EQ(it->second, t.shape) << t.name;
  }
}

TEST(Banet3dGraph, DeclaresItsOptionalOutputs) {
  expectOptionalOutputsAsTheExecutorAssumes(buildBanet3dGraph(48));
}

TEST(Banet3dGraph, EveryTensorIsWrittenOnceBeforeItIsRead) {
  const Graph g = buildBanet3dGraph(48);
  std::map<std::string, std::vector<int>> written;  // per tensor: write count per channel
  for (const auto& t : g.tensors) written[t.name].assign(static_cast<std::size_t>(t.channels), 0);
  auto complete = [&](const std::string& name) {
    for (int n : written.at(name))
      if (n != 1) return false;
    return true;
  };
  for (int c = 0; c < 3; ++c) written[g.left_input][c] = written[g.right_input][c] = 1;
  for (const auto& l : g.layers) {
    SCOPED_TRACE(l.name);
    for (const auto& in : l.inputs) EXPECT_TRUE(complete(in)) << in << " read before written";
    for (const auto& out : l.outputs)
      for (int c = l.out_offset; c < l.out_offset + l.cout; ++c) ++written.at(out).at(c);
  }
  for (const auto& t : g.tensors) EXPECT_TRUE(complete(t.name)) << t.name;
  EXPECT_EQ(g.network, "banet-3d");
  EXPECT_EQ(g.output, "disp_padded");
}

// The plans Network makes (buffers: across shapes; images: by shape, cb 4) replay validly,
// and the fp32 tensors of a 960×544 pass fit 256 MB with buffers at cb 4 and 8 (the
// volumes are 8 channels: cb 16 pads them to twice their size).
TEST(Banet3dGraph, TensorPlanIsValidAndFitsTheBudget) {
  const Graph g = buildBanet3dGraph(48);
  for (const PlanRules& rules :
       {PlanRules{4, true}, PlanRules{8, true}, PlanRules{16, true}, PlanRules{4, false}}) {
    SCOPED_TRACE("cb " + std::to_string(rules.cb) + (rules.across_shapes ? " buffers" : " images"));
    const TensorPlan plan = planTensors(g, {}, false, rules);
    expectValidPlan(g, plan, rules, {});
    for (const auto& t : g.tensors)  // the planner's sizes are the formula's
      EXPECT_EQ(4.0 * static_cast<double>(tensorElements(t, rules.cb, 544, 960)),
                tensorBytes(t, 544, 960, rules.cb))
          << t.name;
    const double mb = plannedBytes(g, plan, 544, 960, rules.cb) / 1e6;
    std::cout << "[plan 3d] 960x544 f32 cb" << rules.cb
              << (rules.across_shapes ? " buffers: " : " images: ") << mb << " MB in "
              << plan.slot_tensor.size() << " slots\n";
    // A regression guard on the planner, not a tolerance: measured 202 (cb 4) and 206 (cb 8)
    // MB (2026-12-22); one more 8-channel volume at 1/4 would add 50 MB.
    if (rules.across_shapes && rules.cb <= 8) {
      EXPECT_LE(mb, 256.0);
    }
  }
  // One-channel volumes hold their D slices as channels: whole blocks, D = 48.
  for (const auto& t : g.tensors)
    if (t.name == "corr" || t.name == "agg0" || t.name == "agg1") {
      EXPECT_EQ(tensorElements(t, 16, 544, 960), 48u * 136 * 240) << t.name;
    }
}

// The arena of buffer storage (planArena) replays validly and needs less than the slots.
TEST(Banet3dGraph, ArenaIsValidAndSmallerThanTheSlots) {
  const Graph g = buildBanet3dGraph(48);
  for (int cb : {4, 8}) {
    SCOPED_TRACE("cb " + std::to_string(cb));
    const ArenaPlan plan = planArena(g, tensorLifetimes(g, {}, false),
                                     fp32TensorBytes(g, 544, 960, cb), cb, 544, 960, 256);
    expectValidArena(g, plan, cb, {});
    const double slots =
        plannedBytes(g, planTensors(g, {}, false, PlanRules{cb, true}), 544, 960, cb);
    std::cout << "[arena 3d] 960x544 f32 cb" << cb << ": " << plan.placement.bytes / 1e6
              << " MB (slots " << slots / 1e6 << " MB of tensors)\n";
    EXPECT_LT(static_cast<double>(plan.placement.bytes), slots);
  }
}

TEST(Banet3dGraph, VolumesHaveTheirDepthAtEachLevel) {
  const Graph g = buildBanet3dGraph(48);
  const struct {
    const char* tensor;
    int channels, scale, depth;
  } want[] = {{"f4_left", 96, 4, 1},
              {"f8_left", 64, 8, 1},
              {"f16_left", 192, 16, 1},
              {"f32_left", 160, 32, 1},
              {"s2_left", 32, 2, 1},
              {"corr", 1, 4, 48},
              {"cv", 8, 4, 48},
              {"cost_agg0.conv0", 8, 4, 48},
              {"cost_agg0.conv1", 16, 8, 24},
              {"cost_agg0.conv2", 32, 16, 12},
              {"cost_agg0.conv3", 48, 32, 6},
              {"cost_agg1.agg1.1", 32, 16, 12},
              {"cost_agg1.agg2.1", 16, 8, 24},
              {"agg0", 1, 4, 48},
              {"agg1", 1, 4, 48},
              {"attn", 1, 4, 1},
              {"d0", 1, 4, 1},
              {"up_logits", 9, 1, 1}};
  for (const auto& w : want) {
    SCOPED_TRACE(w.tensor);
    const TensorSpec& t = g.tensor(w.tensor);
    EXPECT_EQ(t.channels, w.channels);
    EXPECT_EQ(t.scale, w.scale);
    EXPECT_EQ(t.depth, w.depth);
  }
  // A volume's elements: blocks × depth × pixels (cb 4: cv's 8 channels are 2 blocks).
  EXPECT_EQ(tensorElements(g.tensor("cv"), 4, 64, 96), 8u * 48 * 16 * 24);
  EXPECT_THROW(buildBanet3dGraph(44), std::invalid_argument);  // 44/8 is not whole
}

TEST(Banet3dGraph, EveryLayerDeclaresTheStageOfItsModule) {
  const Graph g = buildBanet3dGraph(48);
  std::map<Stage, int> count;
  for (const auto& l : g.layers) {
    SCOPED_TRACE(l.name);
    ++count[l.stage];
    EXPECT_EQ(g.stageOf(l.name), l.stage);
    const auto starts = [&](const char* p) { return l.name.rfind(p, 0) == 0; };
    int want = -1;  // every layer's prefix is one of these
    if (starts("fnet.") || starts("stem_")) want = static_cast<int>(Stage::kFeatures);
    if (starts("conv[") || starts("desc[") || starts("normalize[") || starts("correlation") ||
        starts("corr_stem"))
      want = static_cast<int>(Stage::kCorrelation);
    if (starts("spa_att.") || starts("bilateral_split")) want = static_cast<int>(Stage::kAttention);
    if (starts("cost_agg0.")) want = static_cast<int>(Stage::kDetailAggregation);
    if (starts("cost_agg1.")) want = static_cast<int>(Stage::kSmoothAggregation);
    if (starts("spx") || starts("regression") || starts("context_upsample"))
      want = static_cast<int>(Stage::kRegressionUpsample);
    EXPECT_EQ(static_cast<int>(l.stage), want);
  }
  EXPECT_EQ(count.size(), static_cast<std::size_t>(kStageCount));
  EXPECT_EQ(g.stageOf("crop_output"), Stage::kRegressionUpsample);  // the executor's own
}

TEST(Banet3dGraph, HasTheExpectedLayers) {
  const Graph g = buildBanet3dGraph(48);
  std::map<LayerKind, int> count;
  for (const auto& l : g.layers) ++count[l.kind];
  // Per hourglass: conv0..3, downconv1..3, concat1/2 and agg1/agg2 (two each); corr_stem.
  EXPECT_EQ(count[LayerKind::kConv3d], 2 * (4 + 3 + 2 + 4) + 1);
  EXPECT_EQ(count[LayerKind::kDeconv3d], 2 * 3);  // upconv1..3
  EXPECT_EQ(count[LayerKind::kMultiply], 2 * 6);  // gce_4, _8, _16, _32, _16_up, _8_up
  EXPECT_EQ(count[LayerKind::kNormalize], 2);     // left and right matching features
  EXPECT_EQ(count[LayerKind::kCorrelation], 1);
  EXPECT_EQ(count[LayerKind::kSplit], 1);
  EXPECT_EQ(count[LayerKind::kRegression], 1);
}

}  // namespace
}  // namespace banet::model
