// The parts BANet-2D's and BANet-3D's graphs are built from: a Builder that declares
// tensors and appends checked layers, and the blocks both networks have (MobileNetV2
// backbone, the feature net's DeconvLayer, BasicConv, the spatial attention, regression and
// context upsampling), each taking what differs between the two (activation, transposed-conv
// kernel, widths) as arguments. Layer names start with their module's checkpoint prefix
// ("fnet.block1.0.conv_pw[left]" for the per-image parts).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "host/model/graph.h"

namespace banet::model {

// Grows a Graph: declares tensors, appends layers in the current stage and checks that
// every layer reads declared tensors and writes where its channels fit at the right scale
// and depth.
class Builder {
 public:
  explicit Builder(Graph& graph) : g_(graph) {}

  void setStage(Stage stage) { stage_ = stage; }
  std::string declare(const std::string& name, int channels, int scale, int depth = 1);
  const TensorSpec& get(const std::string& name) const;  // throws std::logic_error
  // Appends `layer`, whose output is at `scale` with `depth` slices; declares outputs that
  // are new with the layer's channel count. Returns the name of its first output.
  std::string add(LayerSpec layer, int scale, int depth = 1);

 private:
  const TensorSpec* find(const std::string& name) const;
  Graph& g_;
  Stage stage_ = Stage::kFeatures;
};

// A weighted layer: keys <key>.weight (and <key>.bias), BatchNorm <bn>.* folded in.
struct Conv {
  std::string key;
  std::string bn;  // empty: no BatchNorm
  bool bias = false;
  int cin = 0, cout = 0, k = 3, stride = 1;
  ops::Activation act = ops::Activation::kNone;
};

// The layer of `kind` named `name` that reads `in` and writes `out` (empty: a tensor named
// as the layer) at channel `offset`, with the keys, sizes and activation of `c`.
LayerSpec weighted(LayerKind kind, const std::string& name, const std::string& in,
                   const std::string& out, const Conv& c, int offset, const std::string& residual);

// "name" for the shared parts, "name[left]" for the per-image feature net and stems.
std::string tag(const std::string& name, const std::string& side);

// Dense 2-D conv; 1×1 stride-1 ones go to the register-tiled pointwise op. `out` empty: a
// new tensor named as the layer.
std::string conv(Builder& b, const std::string& name, const std::string& in, const std::string& out,
                 const Conv& c, int offset = 0, const std::string& residual = {});
std::string depthwise(Builder& b, const std::string& name, const std::string& in, const Conv& c);
// Transposed 2-D conv, stride 2: twice the input size.
std::string deconv(Builder& b, const std::string& name, const std::string& in,
                   const std::string& out, const Conv& c, int offset = 0,
                   const std::string& residual = {});
// Bilinear resize of `in` into `out` at `offset` and `scale`; at the input's own scale (and
// for a volume, the same depth) it is an exact copy, which is how a tensor that is also used
// elsewhere enters a concat.
void resize(Builder& b, const std::string& name, const std::string& in, const std::string& out,
            int offset, int scale);

// BasicConv: conv without bias, BatchNorm <p>.bn, `act` (BANet-2D ReLU6, BANet-3D
// LeakyReLU); keys <p>.conv.weight.
std::string basicConv(Builder& b, const std::string& p, const std::string& side,
                      const std::string& in, int cin, int cout, ops::Activation act, int k = 3,
                      int stride = 1, const std::string& out = {}, int offset = 0);
// Its transposed form, stride 2 with kernel `k` (BANet-2D 3 with output padding, BANet-3D 4).
std::string basicDeconv(Builder& b, const std::string& p, const std::string& side,
                        const std::string& in, int cin, int cout, ops::Activation act, int k,
                        const std::string& out, int offset);
// DeconvLayer: BasicDeconv cin→cout into a 2·cout concat, the skip copied behind it, then
// BasicConv 2·cout→2·cout 3×3.
std::string deconvLayer(Builder& b, const std::string& p, const std::string& side,
                        const std::string& in, const std::string& skip, int cin, int cout,
                        ops::Activation act, int deconv_k, const std::string& out = {});

// timm's MobileNetV2-1.0 (fnet.conv_stem .. fnet.block4, ReLU6 in both networks) on
// `image`; returns its x4, x8, x16 (after block3.4) and x32 outputs, the last one named
// `x32_name` when given.
std::vector<std::string> mobileNetV2(Builder& b, const std::string& side, const std::string& image,
                                     const std::string& x32_name = {});

// Per image, the front both networks share (the image_features of tools/banet_ref.py):
// mobileNetV2, the feature net's upsampling path (DeconvLayers 160→96 into f16_<side>,
// 192→32 into f8_<side>, 64→24), fnet.conv4 48→conv4_out into f4_<side> channels
// [0, conv4_out), then stem_2 (3→s2 stride 2, s2→s2: s2_<side>) and stem_4 (s2→s4 stride
// 2, s4→s4) into f4_<side> behind it. BANet-2D: 32, 16, 32; BANet-3D: 48, 32, 48, x32
// named f32_<side>.
struct ImageFront {
  int conv4_out = 0, s2 = 0, s4 = 0;
  ops::Activation act = ops::Activation::kRelu6;
  int deconv_k = 3;
  bool name_x32 = false;
};
void imageFront(Builder& b, const std::string& side, const std::string& image, const ImageFront& f);

// spa_att: BasicConvs `width` wide on F4/F8/F16, the coarse two resized to 1/4 into one
// concat, lastconv, attn 5×5 + sigmoid → `out` (1 channel at 1/4).
void spatialAttention(Builder& b, const int (&in_channels)[3], int width, ops::Activation act,
                      const std::string& out);

// The regression `agg0`, `agg1`, `attn` → d0, then spx_4 (on f4_left), spx_2 (with
// s2_left), spx.0 → up_logits and the context upsampling → disp_padded.
struct UpsamplingPath {
  int f4_channels = 0, s2_channels = 0, width = 0;  // spx_4's input, spx_2's skip, spx_4 out
  ops::Activation act = ops::Activation::kRelu6;
  int deconv_k = 3;
};
void regressionAndUpsampling(Builder& b, int num_disp, const UpsamplingPath& path);

// The bilateral network both papers' models are: per image the front, the cost volume "cv"
// (`cost_volume`), the attention "attn", the bilateral split of cv by A, the detail and
// smooth aggregations (`aggregation(prefix, in, out)`: cost_agg0 on cv_detail → agg0,
// cost_agg1 on cv_smooth → agg1), then regression and upsampling; each part in its stage.
struct BilateralNetwork {
  std::string network;  // Graph::network
  ImageFront front;
  int attention_inputs[3] = {0, 0, 0};  // F4, F8, F16 channels
  int attention_width = 0;
  int cost_channels = 0;  // of cv
  int cost_depth = 1;     // of cv: 1, or D for a volume
  UpsamplingPath upsampling;
  std::function<void(Builder&)> cost_volume;
  std::function<void(Builder&, const std::string& prefix, const std::string& in,
                     const std::string& out)>
      aggregation;
};
Graph buildBilateralNetwork(const BilateralNetwork& n, int num_disp);

}  // namespace banet::model
