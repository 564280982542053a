// Tests of the expansion and projection fusions (host/model/graph_fusion.cpp) on the BANet-2D
// layer list,
// without a device: which pairs it fuses, that the fused graph reads the same weights and
// is still a valid pass (its memory plan: Banet2dGraph.FusedPlansAreValidAndSmaller). That the
// fused network computes the same bits: Banet2dGoldenRepeat.RunsAreBitIdentical (unfused with
// keep_all_tensors) and the golden tests, which run the default fusion.
#include "host/model/graph_fusion.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <set>

#include "host/model/banet2d_graph.h"
#include "host/model/layer_ops.h"

namespace banet::model {
namespace {

int count(const Graph& g, LayerKind kind) {
  int n = 0;
  for (const auto& l : g.layers) n += l.kind == kind;
  return n;
}

// Every layer reads tensors an earlier layer wrote (or the inputs), and writes tensors of
// the graph; no tensor is left that nothing writes.
void expectValidPass(const Graph& g) {
  std::set<std::string> names, written = {g.left_input, g.right_input};
  for (const auto& t : g.tensors) names.insert(t.name);
  for (const auto& l : g.layers) {
    SCOPED_TRACE(l.name);
    for (const auto& in : l.inputs) EXPECT_TRUE(written.count(in)) << in << " read before written";
    for (const auto& out : l.outputs) {
      EXPECT_TRUE(names.count(out)) << out << " is not a tensor of the graph";
      written.insert(out);
    }
  }
  for (const auto& name : names) EXPECT_TRUE(written.count(name)) << name << " never written";
}

TEST(GraphFusion, StridedFusesTheStrideTwoExpansions) {
  const Graph plain = buildBanet2dGraph(48);
  Graph g = plain;
  // Per image block1.0, block2.0, block3.3.0, block4.0; per aggregation branch conv1, conv3.
  EXPECT_EQ(fuseExpansions(g, ExpandFusion::kStrided, {}), 2 * 4 + 2 * 2);
  EXPECT_EQ(count(g, LayerKind::kExpandDepthwise), 12);
  EXPECT_EQ(g.layers.size(), plain.layers.size() - 12);
  EXPECT_EQ(g.tensors.size(), plain.tensors.size() - 12);
  for (const auto& l : g.layers) {
    if (l.kind != LayerKind::kExpandDepthwise) continue;
    SCOPED_TRACE(l.name);
    EXPECT_EQ(l.stride, 2);
    ASSERT_EQ(l.fused_before.size(), 1u);
    const LayerSpec& e = l.fused_before[0];
    EXPECT_EQ(e.kind, LayerKind::kPointwise);
    EXPECT_EQ(e.cout, l.cout);
    EXPECT_EQ(e.cin, l.cin);
    EXPECT_EQ(e.act, ops::Activation::kRelu6);
    EXPECT_NE(l.name.find("dw"), std::string::npos);  // named as the depthwise conv
  }
  expectValidPass(g);
  EXPECT_EQ(expectedWeights(g), expectedWeights(plain));  // the same checkpoint, the same shapes
}

TEST(GraphFusion, AutoFusesTheStrideTwoExpansionsOfFewInputChannels) {
  const Graph plain = buildBanet2dGraph(48);
  Graph g = plain;
  // Per image block1.0 (16 input channels), block2.0 (24), block3.3.0 (32), not block4.0
  // (96); per aggregation branch conv1 (32), not conv3 (64).
  EXPECT_EQ(fuseExpansions(g, ExpandFusion::kAuto, {}), 2 * 3 + 2 * 1);
  for (const auto& l : g.layers) {
    if (l.kind != LayerKind::kExpandDepthwise) continue;
    SCOPED_TRACE(l.name);
    EXPECT_EQ(l.stride, 2);
    EXPECT_LE(l.cin, kAutoMaxInputChannels);
  }
  EXPECT_NO_THROW((void)g.tensor("fnet.block4.0.conv_pw[left]"));
  EXPECT_THROW((void)g.tensor("fnet.block1.0.conv_pw[left]"), std::out_of_range);
  expectValidPass(g);
  EXPECT_EQ(expectedWeights(g), expectedWeights(plain));
}

TEST(GraphFusion, AllFusesEveryExpansionAndNoneNothing) {
  const Graph plain = buildBanet2dGraph(48);
  Graph all = plain;
  // 15 inverted residuals per image (block0 has no expansion), 22 MV2 per branch.
  EXPECT_EQ(fuseExpansions(all, ExpandFusion::kAll, {}), 2 * 15 + 2 * 22);
  EXPECT_EQ(count(all, LayerKind::kDepthwise), 2);  // block0's, one per image
  expectValidPass(all);
  EXPECT_EQ(expectedWeights(all), expectedWeights(plain));
  Graph none = plain;
  EXPECT_EQ(fuseExpansions(none, ExpandFusion::kNone, {}), 0);
  EXPECT_EQ(none.layers.size(), plain.layers.size());
}

TEST(GraphFusion, KeptTensorsAreNotFusedAway) {
  Graph g = buildBanet2dGraph(48);
  const std::string expanded = "fnet.block1.0.conv_pw[left]";
  ASSERT_NO_THROW((void)g.tensor(expanded));
  EXPECT_EQ(fuseExpansions(g, ExpandFusion::kStrided, {expanded}), 11);
  EXPECT_NO_THROW((void)g.tensor(expanded));
  EXPECT_THROW((void)g.tensor("fnet.block1.0.conv_pw[right]"), std::out_of_range);
}

// The upsampling head: spx.0 (k4 deconv to 9 logits) and the context upsampling become one
// layer named as the deconv, reading its features and the coarse disparity, writing the
// disparity; the logits are gone, the weights read are the same. Not when they are kept.
TEST(GraphFusion, UpsamplingHeadFusesSpx0AndTheContextUpsampling) {
  for (const bool fuse_expansions : {false, true}) {
    Graph g = buildBanet2dGraph(48);
    if (fuse_expansions) fuseExpansions(g, ExpandFusion::kAuto, {});
    const auto weights = expectedWeights(g);
    const std::size_t layers = g.layers.size();
    EXPECT_EQ(fuseUpsamplingHead(g, {}), 1);
    EXPECT_EQ(g.layers.size(), layers - 1);
    EXPECT_EQ(count(g, LayerKind::kUpsample), 0);
    EXPECT_EQ(count(g, LayerKind::kDeconvUpsample), 1);
    EXPECT_THROW((void)g.tensor("up_logits"), std::out_of_range);
    const LayerSpec& head = g.layers.back();
    EXPECT_EQ(head.kind, LayerKind::kDeconvUpsample);
    EXPECT_EQ(head.name, "spx.0");
    EXPECT_EQ(head.inputs, (std::vector<std::string>{"spx_2.concat", "d0"}));
    EXPECT_EQ(head.outputs, (std::vector<std::string>{g.output}));
    EXPECT_EQ(head.cout, 9);
    EXPECT_EQ(expectedWeights(g), weights);
    expectValidPass(g);
    EXPECT_EQ(fuseUpsamplingHead(g, {}), 0);  // nothing left to fuse
  }
  Graph kept = buildBanet2dGraph(48);
  EXPECT_EQ(fuseUpsamplingHead(kept, {"up_logits"}), 0);
  EXPECT_NO_THROW((void)kept.tensor("up_logits"));
}

// Depthwise conv + projection: after the expansions (auto), each remaining depthwise conv is
// followed by its block's projection, and the caller's rule picks which pairs fuse. The fused
// layer is named as the projection, reads the depthwise conv's input, and carries the
// depthwise conv; the weights read are the same.
TEST(GraphFusion, ProjectionsFuseTheChosenDepthwiseConvs) {
  Graph plain = buildBanet2dGraph(48);
  fuseExpansions(plain, ExpandFusion::kAuto, {});
  const auto weights = expectedWeights(plain);
  const int depthwise = count(plain, LayerKind::kDepthwise);
  // Per image block0, block1.1, block2.1-2, block3.3.1-3, block3.4.0-2, block4.0-2 (13);
  // per aggregation branch conv0.0-3, conv2.0-5, conv3, conv4.0-7, redir1, redir2 (21).
  EXPECT_EQ(depthwise, 2 * 13 + 2 * 21);
  Graph all = plain;
  EXPECT_EQ(fuseProjections(all, {}, [](const LayerSpec&, const LayerSpec&) { return true; }),
            depthwise);
  EXPECT_EQ(count(all, LayerKind::kDepthwise), 0);
  EXPECT_EQ(count(all, LayerKind::kDepthwiseProject), depthwise);
  EXPECT_EQ(count(all, LayerKind::kExpandDepthwise), count(plain, LayerKind::kExpandDepthwise));
  EXPECT_EQ(all.tensors.size(), plain.tensors.size() - depthwise);
  for (const auto& l : all.layers) {
    if (l.kind != LayerKind::kDepthwiseProject) continue;
    SCOPED_TRACE(l.name);
    ASSERT_EQ(l.fused_before.size(), 1u);
    const LayerSpec& d = l.fused_before[0];
    EXPECT_EQ(d.kind, LayerKind::kDepthwise);
    EXPECT_EQ(l.cin, d.cout);
    EXPECT_EQ(l.inputs, d.inputs);
    EXPECT_EQ(d.act, ops::Activation::kRelu6);
    EXPECT_THROW((void)all.tensor(d.outputs[0]), std::out_of_range);
  }
  expectValidPass(all);
  EXPECT_EQ(expectedWeights(all), weights);

  // The network's CPU rule at 16-lane blocks: projections to at most 32 channels (one group
  // of two output blocks): per image block0, block1.1, block2.1-2; per branch conv0.0-3, redir1.
  Graph narrow = plain;
  EXPECT_EQ(fuseProjections(narrow, {},
                            [](const LayerSpec&, const LayerSpec& p) { return p.cout <= 32; }),
            2 * 4 + 2 * 5);
  expectValidPass(narrow);
  EXPECT_EQ(expectedWeights(narrow), weights);

  Graph kept = plain;
  EXPECT_EQ(fuseProjections(kept, {"fnet.block1.1.conv_dw[left]"},
                            [](const LayerSpec&, const LayerSpec&) { return true; }),
            depthwise - 1);
  EXPECT_NO_THROW((void)kept.tensor("fnet.block1.1.conv_dw[left]"));
}

TEST(GraphFusion, NamesParseBack) {
  for (ExpandFusion f :
       {ExpandFusion::kNone, ExpandFusion::kAuto, ExpandFusion::kStrided, ExpandFusion::kAll}) {
    ExpandFusion parsed = ExpandFusion::kNone;
    EXPECT_TRUE(expandFusionFromName(expandFusionName(f), &parsed));
    EXPECT_EQ(parsed, f);
  }
  ExpandFusion unchanged = ExpandFusion::kAll;
  EXPECT_FALSE(expandFusionFromName("Strided", &unchanged));
  EXPECT_EQ(unchanged, ExpandFusion::kAll);
}

}  // namespace
}  // namespace banet::model
