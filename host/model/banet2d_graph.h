// BANet-2D as data: the tensors and the layer list of one forward pass, built by small
// builder functions from the architecture note (docs: ../shared/docs/banet-architecture.md,
// tools/banet_ref.py is the reference it follows). Nothing here touches a device; the
// executor (host/model/banet2d.cpp) binds weights and runs the list in order.
#pragma once

#include <string>
#include <vector>

#include "host/ops/activation.h"

namespace banet::model {

// What a layer computes; the op each maps to is in host/model/layer_ops.cpp.
enum class LayerKind {
  kConv,         // ops::Conv2d: dense k×k, stride 1/2 (weight [cout][cin][k][k])
  kPointwise,    // ops::PointwiseConv: 1×1 (weight [cout][cin][1][1])
  kDepthwise,    // ops::DepthwiseConv3x3 (weight [c][1][3][3])
  kDeconv,       // ops::ConvTranspose2d: k3 op1 or k4, stride 2 (weight [cin][cout][k][k])
  kResize,       // ops::ResizeBilinear to the output's size (same size: an exact copy)
  kCorrelation,  // ops::CorrelationVolume (weight: build_cv.reduce_mean [1][C][1][1])
  kSplit,        // ops::BilateralSplit: outputs A⊙cv, (1−A)⊙cv
  kMultiply,     // ops::Elementwise multiply: image guide x ⊙ G
  kRegression,   // ops::DisparityRegression: fusion, softmax, soft-argmin
  kUpsample,     // ops::ContextUpsample: softmax of 9 logits, ×4 convex upsampling
  // ops::ExpandDepthwise: a kPointwise expansion fused into the kDepthwise conv that reads it
  // (graph_fusion.h); the layer's own fields are the depthwise conv's, `fused_before` holds
  // the expansion.
  kExpandDepthwise,
};

const char* layerKindName(LayerKind kind);

// A tensor of the forward pass: `channels` × (padded H / scale) × (padded W / scale).
struct TensorSpec {
  std::string name;
  int channels = 0;
  int scale = 1;
};

struct LayerSpec {
  std::string name;  // unique; the label in profiles ("fnet.block1.0.conv_pw[left]")
  LayerKind kind = LayerKind::kConv;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;  // one, or two for kSplit
  int out_offset = 0;                // first channel of this layer's output in outputs[0]
  std::string residual;              // tensor added before the activation, or empty
  std::string weight;                // checkpoint key of the weight, or empty
  std::string bias;                  // key of the layer's own bias, or empty
  std::string bn;                    // prefix of a BatchNorm folded into the layer, or empty
  int cin = 0, cout = 0, ksize = 1, stride = 1;
  ops::Activation act = ops::Activation::kNone;
  // The layers fused in front of this one, in execution order (kExpandDepthwise: the
  // expansion, whose output tensor no longer exists); empty for every other kind.
  std::vector<LayerSpec> fused_before;
};

struct Graph {
  std::vector<TensorSpec> tensors;
  std::vector<LayerSpec> layers;  // in execution order
  std::string left_input, right_input, output;
  // The attention map A (1 channel, 1/4 resolution), an output on request. The other one,
  // the confidence, is a second output the kRegression layer writes only when asked.
  std::string attention;

  const TensorSpec& tensor(const std::string& name) const;  // throws std::out_of_range
};

// The stages of a forward pass, the groups per-stage timings sum (the C API's
// banet_stage, in the same order).
enum class Stage {
  kFeatures,            // feature nets and stems: fnet.*, stem_*
  kCorrelation,         // build_cv.*, cost_stem
  kAttention,           // spa_att.*, bilateral_split
  kDetailAggregation,   // cost_agg0.*
  kSmoothAggregation,   // cost_agg1.*
  kRegressionUpsample,  // everything else: regression, spx*, upsampling, input, crops
};
constexpr int kStageCount = 6;

const char* stageName(Stage stage);  // "features", "correlation", ...
// The stage of a launch by its label: a layer name ("fnet.block1.0.conv_pw[left]") or one
// of the executor's own labels ("left_input", "crop_output").
Stage stageOfLabel(const std::string& label);

// The complete BANet-2D inference graph for `num_disp` disparity planes (48 for the
// authors' max_disp 192). Tensors the golden tests compare carry the fixture names:
// left_padded, right_padded, f4_left, f4_right, f8_left, f16_left, s2_left, corr, cv,
// attn, agg0, agg1, d0, up_logits (softmax of it = up_weights), disp_padded.
Graph buildBanet2dGraph(int num_disp);

}  // namespace banet::model
