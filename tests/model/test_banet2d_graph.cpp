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
#include "tests/model/optional_outputs_check.h"
#include "tests/model/plan_check.h"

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

TEST(Banet2dGraph, DeclaresItsOptionalOutputs) {
  expectOptionalOutputsAsTheExecutorAssumes(buildBanet2dGraph(48));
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
  EXPECT_EQ(tensorElements(TensorSpec{"image", 3, 1, 1, true}, 16, 64, 96), 4u * 64 * 96);
}

// The images and the disparity, the full-resolution tensors of at most 4 channels, are held
// narrow (4 lanes a pixel): at cb 16 the plan of Network's default fusion at 544×960 then
// needs 84 MB of fp32 tensors, not 134 (the two images and the disparity took a 33 MB block
// each; 99 MB with the upsampling head's 9 logits stored, 33 MB at full resolution).
TEST(Banet2dGraph, FullResolutionImagesAndDisparityAreNarrow) {
  Graph g = buildBanet2dGraph(48);
  std::set<std::string> narrow;
  for (const auto& t : g.tensors)
    if (t.narrow) narrow.insert(t.name);
  EXPECT_EQ(narrow, (std::set<std::string>{g.left_input, g.right_input, g.output}));
  fuseExpansions(g, ExpandFusion::kAuto, {});
  fuseUpsamplingHead(g, {});
  const PlanRules across{16, true};
  const TensorPlan plan = planTensors(g, {}, false, across);
  expectValidPlan(g, plan, across, {});
  const double bytes = plannedBytes(g, plan, 544, 960, 16);
  std::cout << "[plan] 544x960 f32_cb16 fusion auto, head fused: " << bytes / 1e6 << " MB\n";
  // A regression guard on the plan, not a tolerance: 84.1 MB measured (2026-12-22).
  EXPECT_LT(bytes, 85e6);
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
  const double shape_bytes = plannedBytes(g, shape_plan, 544, 960, 8);
  const double across_bytes = plannedBytes(g, across_plan, 544, 960, 8);
  std::cout << "[plan] 544x960 f32_cb8: " << g.tensors.size() << " tensors; by shape "
            << shape_plan.slot_tensor.size() << " slots, " << shape_bytes / 1e6
            << " MB; across shapes " << across_plan.slot_tensor.size() << " slots, "
            << across_bytes / 1e6 << " MB (one buffer per tensor: " << all / 1e6 << " MB)\n";
  // Regression guards on the planner, not tolerances: measured 0.24 and 0.32 (2026-12-22:
  // partial blocks share too, zeroed first; 0.46 before).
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
    bytes[f] = plannedBytes(g, plan, 544, 960, 8);
    std::cout << "[plan] 544x960 f32_cb8 fusion " << expandFusionName(f) << ": " << bytes[f] / 1e6
              << " MB of tensors in " << plan.slot_tensor.size() << " slots\n";
  }
  // The auto set includes the largest tensor of the pass (fnet.block1.0's expansion, 96
  // channels at 1/2 resolution): fusing it must lower the total, fusing more not raise it.
  EXPECT_LT(bytes[ExpandFusion::kAuto], bytes[ExpandFusion::kNone]);
  EXPECT_LE(bytes[ExpandFusion::kStrided], bytes[ExpandFusion::kAuto]);
  EXPECT_LE(bytes[ExpandFusion::kAll], bytes[ExpandFusion::kStrided]);
}

// A partial block (9 channels in blocks of 8) may share another shape's memory only zeroed
// first (its padding lanes would be that tensor's values); whole blocks share as they are.
// Buffer storage holds a pass in one arena (planArena): every tensor, the two images'
// staging and the crop's plane. At 544×960 in fp32 the arena is the most bytes live at one
// layer (the right feature net's 144-channel expansion and depthwise output beside the
// left's features): 70.5 MB at cb 16, where the slots took 84 MB of tensors and the staging
// and the plane another 5.2 MB. Kept tensors share nothing and the plan stays valid.
TEST(Banet2dGraph, ArenaHoldsAPassInTheMostBytesLiveAtOnce) {
  Graph g = buildBanet2dGraph(48);
  fuseExpansions(g, ExpandFusion::kAuto, {});
  fuseUpsamplingHead(g, {});
  for (int cb : {4, 8, 16}) {
    SCOPED_TRACE("cb " + std::to_string(cb));
    const ArenaPlan plan = planArena(g, tensorLifetimes(g, {}, false),
                                     fp32TensorBytes(g, 544, 960, cb), cb, 544, 960, 256);
    expectValidArena(g, plan, cb, {});
    const double mb = plan.placement.bytes / 1e6, live = peakLiveBytes(plan.items) / 1e6;
    const TensorPlan slots = planTensors(g, {}, false, PlanRules{cb, true});
    std::cout << "[arena] 544x960 f32_cb" << cb << ": " << mb << " MB (most live at once " << live
              << " MB; slots " << plannedBytes(g, slots, 544, 960, cb) / 1e6 << " MB of tensors)\n";
    EXPECT_LT(mb, plannedBytes(g, slots, 544, 960, cb) / 1e6);
    // A regression guard on the placement, not a tolerance: measured 70.5 MB at cb 16 and
    // 8, its lower bound at cb 16 (2026-12-22).
    if (cb == 16) {
      EXPECT_LT(mb, 71.0);
    }
  }
  const std::set<std::string> keep{"f4_left", "attn", "cv"};
  const ArenaPlan kept =
      planArena(g, tensorLifetimes(g, keep, false), fp32TensorBytes(g, 64, 96, 8), 8, 64, 96, 256);
  expectValidArena(g, kept, 8, keep);
  const ArenaPlan every =
      planArena(g, tensorLifetimes(g, {}, true), fp32TensorBytes(g, 64, 96, 8), 8, 64, 96, 256);
  std::uint64_t sum = 0;
  for (const ArenaItem& item : every.items) sum += (item.bytes + 255) / 256 * 256;
  EXPECT_EQ(every.placement.bytes, sum - 2 * 4 * 64 * 96);  // the stagings share, nothing else
}

TEST(Banet2dGraph, TensorPlanZeroesPartialBlocksThatShareAcrossShapes) {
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
  // a (16) dies at layer 1, so c (9, at layer 2) and d (8, at layer 3) may reuse its memory.
  g.layers = {layer("0", {"l", "r"}, "a"), layer("1", {"a"}, "b"), layer("2", {"b"}, "c"),
              layer("3", {"c"}, "d"), layer("4", {"d"}, "out")};
  const TensorPlan plan = planTensors(g, {}, false, PlanRules{8, true});
  const auto slot = [&](int t) { return plan.slot_of[t]; };
  EXPECT_EQ(slot(4 /*c*/), slot(2 /*a*/)) << "a partial block did not share";
  EXPECT_TRUE(plan.zero_first[4]) << "a partial block in another shape's memory is not zeroed";
  EXPECT_FALSE(plan.zero_first[2]);  // whole blocks
  EXPECT_FALSE(plan.zero_first[3]);
  expectValidPlan(g, plan, PlanRules{8, true}, {});
  const TensorPlan by_shape = planTensors(g, {}, false, PlanRules{8, false});
  EXPECT_NE(by_shape.slot_of[4], by_shape.slot_of[2]);
  EXPECT_FALSE(by_shape.zero_first[4]);  // only its own shape: zero padding stays zero
  expectValidPlan(g, by_shape, PlanRules{8, false}, {});
}

}  // namespace
}  // namespace banet::model
