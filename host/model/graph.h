// A stereo network as data: the tensors and the layer list of one forward pass. BANet-2D
// (host/model/banet2d_graph.h) and BANet-3D (host/model/banet3d_graph.h) are two such
// graphs, built from the shared parts in host/model/graph_builder.h; nothing here touches a
// device. The executor binds weights to the layers and runs them in order.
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
  kCorrelation,  // ops::CorrelationVolume (weight: build_cv.reduce_mean [1][C][1][1]; none
                 // for a volume output, whose mean weights are 1/C)
  kSplit,        // ops::BilateralSplit: outputs A⊙cv, (1−A)⊙cv (a volume: A over every slice)
  kMultiply,     // ops::Elementwise multiply: image guide x ⊙ G (a volume: G over every slice)
  kRegression,   // ops::DisparityRegression: fusion, softmax, soft-argmin
  kUpsample,     // ops::ContextUpsample: softmax of 9 logits, ×4 convex upsampling
  // ops::ExpandDepthwise: a kPointwise expansion fused into the kDepthwise conv that reads it
  // (graph_fusion.h); the layer's own fields are the depthwise conv's, `fused_before` holds
  // the expansion.
  kExpandDepthwise,
  kNormalize,  // ops::L2Normalize: each pixel's vector over the channels to unit length
  kConv3d,     // ops::Conv3d: dense k×k×k, stride 1/2 (weight [cout][cin][k][k][k])
  kDeconv3d,   // ops::ConvTranspose3d: k4 s2 p1 (weight [cin][cout][4][4][4])
  // ops::DeconvContextUpsample: a k4 kDeconv to the 9 logits fused with the kUpsample that
  // reads them (graph_fusion.h); the layer's own fields are the deconv's, its inputs the
  // deconv's features and the upsampling's coarse disparity, its output the upsampling's.
  kDeconvUpsample,
  // ops::DepthwiseProject: a kDepthwise conv fused into the kPointwise projection that reads
  // it (graph_fusion.h); the layer's own fields are the projection's (cin: the depthwise
  // conv's channels), `fused_before` holds the depthwise conv.
  kDepthwiseProject,
};

const char* layerKindName(LayerKind kind);

// The stages of a forward pass, the groups per-stage timings sum (the C API's
// banet_stage, in the same order). Both networks have each: every layer declares its own.
enum class Stage {
  kFeatures,            // feature nets and stems
  kCorrelation,         // the matching features, the correlation, its stem conv
  kAttention,           // the spatial attention and the bilateral split
  kDetailAggregation,   // cost_agg0
  kSmoothAggregation,   // cost_agg1
  kRegressionUpsample,  // regression, spx*, upsampling, and the executor's input and crops
};
constexpr int kStageCount = 6;

const char* stageName(Stage stage);  // "features", "correlation", ...

// A tensor of the forward pass: `channels` × (padded H / scale) × (padded W / scale), or a
// volume of `depth` slices of that (host/tensor/volume.h: stored as channels × (depth · H /
// scale) × (W / scale)).
struct TensorSpec {
  std::string name;
  int channels = 0;
  int scale = 1;
  int depth = 1;
  // Held in blocks of kNarrowBlock lanes (host/runtime/kernel_config.h, narrowLayout): the
  // full-resolution images and disparity, at most 4 channels; every layer that reads or
  // writes it is built for that.
  bool narrow = false;
};

struct LayerSpec {
  std::string name;  // unique; the label in profiles ("fnet.block1.0.conv_pw[left]")
  LayerKind kind = LayerKind::kConv;
  Stage stage = Stage::kFeatures;
  std::vector<std::string> inputs;
  std::vector<std::string> outputs;  // one, or two for kSplit
  int out_offset = 0;                // first channel of this layer's output in outputs[0]
  std::string residual;              // tensor added before the activation, or empty
  std::string weight;                // checkpoint key of the weight, or empty
  std::string bias;                  // key of the layer's own bias, or empty
  std::string bn;                    // prefix of a BatchNorm folded into the layer, or empty
  int cin = 0, cout = 0, ksize = 1, stride = 1;
  int depth = 1;      // slices of the first input (a volume's D; 1 for a 2-D tensor)
  int out_depth = 1;  // slices of the output
  ops::Activation act = ops::Activation::kNone;
  // The layers fused in front of this one, in execution order (kExpandDepthwise: the
  // expansion, kDepthwiseProject: the depthwise conv, whose output tensors no longer exist);
  // empty for every other kind.
  std::vector<LayerSpec> fused_before;
};

struct Graph {
  std::string network;  // "banet-2d" or "banet-3d", as the checkpoint metadata names it
  std::vector<TensorSpec> tensors;
  std::vector<LayerSpec> layers;  // in execution order
  std::string left_input, right_input, output;
  // The outputs a caller may ask for besides the disparity, each a one-channel graph tensor
  // at 1/4 resolution that the executor upsamples ×4 and crops like the disparity, right
  // after the layer that writes it. `on_request`: that layer writes it only when asked (the
  // regression's confidence, a second output of its kernel); else every pass computes it
  // (the attention map A, which the split reads).
  struct OptionalOutput {
    std::string name;    // "confidence", "attention": NetworkOutputs' fields
    std::string tensor;  // the graph tensor
    bool on_request = false;
  };
  std::vector<OptionalOutput> optional_outputs;

  const TensorSpec& tensor(const std::string& name) const;  // throws std::out_of_range
  // The stage of a launch by its label: a layer's, or kRegressionUpsample for the
  // executor's own labels ("left_input", "crop_output", "confidence_upsample", ...).
  Stage stageOf(const std::string& label) const;
};

}  // namespace banet::model
