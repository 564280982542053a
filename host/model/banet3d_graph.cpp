#include "host/model/banet3d_graph.h"

#include <stdexcept>

#include "host/model/graph_builder.h"

namespace banet::model {
namespace {

using ops::Activation;
constexpr Activation kAct = Activation::kLeakyRelu;  // every BasicConv, 2-D and 3-D
constexpr int kDeconvKernel = 4;                     // every transposed conv: k4 s2 p1
constexpr int kCostChannels = 8;                     // the hourglasses' c

// The image features the hourglasses' excitations read, by level (1/4 .. 1/32).
struct Level {
  const char* feature;
  int channels;
};
constexpr Level kLevels[] = {
    {"f4_left", 96}, {"f8_left", 64}, {"f16_left", 192}, {"f32_left", 160}};

// A 3-D BasicConv: Conv3d without bias, BatchNorm3d <p>.bn, LeakyReLU. `out` empty: a new
// volume named as the layer.
std::string conv3d(Builder& b, const std::string& p, const std::string& in, int cin, int cout,
                   int k = 3, int stride = 1, const std::string& out = {}, int offset = 0) {
  const TensorSpec& t = b.get(in);
  return b.add(weighted(LayerKind::kConv3d, p, in, out,
                        {p + ".conv", p + ".bn", false, cin, cout, k, stride, kAct}, offset, {}),
               t.scale * stride, t.depth / stride);
}

// A k4 s2 p1 ConvTranspose3d: twice the depth, height and width. With a BatchNorm (<p>.bn,
// LeakyReLU; keys <p>.conv.weight) or without (<p>.weight, no activation: upconv3).
std::string deconv3d(Builder& b, const std::string& p, const std::string& in, int cin, int cout,
                     bool basic, const std::string& out = {}, int offset = 0) {
  const TensorSpec& t = b.get(in);
  const Conv c = basic ? Conv{p + ".conv", p + ".bn", false, cin, cout, kDeconvKernel, 2, kAct}
                       : Conv{p, "", false, cin, cout, kDeconvKernel, 2, Activation::kNone};
  return b.add(weighted(LayerKind::kDeconv3d, p, in, out, c, offset, {}), t.scale / 2, t.depth * 2);
}

// conv + desc on both F4, each vector normalised, the channel mean of their products → the
// 1 × D volume corr, corr_stem → cv (8 × D).
void costVolume(Builder& b, int num_disp) {
  std::vector<std::string> unit;
  for (const std::string side : {"left", "right"}) {
    const std::string x = basicConv(b, "conv", side, "f4_" + side, 96, 48, kAct);
    const std::string d =
        conv(b, tag("desc", side), x, {}, {"desc", "", true, 48, 48, 1, 1, Activation::kNone});
    LayerSpec norm;
    norm.name = tag("normalize", side);
    norm.kind = LayerKind::kNormalize;
    norm.inputs = {d};
    norm.outputs = {norm.name};
    norm.cin = norm.cout = 48;
    unit.push_back(b.add(std::move(norm), 4));
  }
  LayerSpec corr;
  corr.name = "correlation";
  corr.kind = LayerKind::kCorrelation;
  corr.inputs = unit;
  corr.outputs = {"corr"};
  corr.cin = 48;
  corr.cout = 1;  // one channel of D slices
  b.add(std::move(corr), 4, num_disp);
  conv3d(b, "corr_stem", "corr", 1, kCostChannels, 3, 1, "cv");
}

// volume ⊙ sigmoid(im_att(feature)) over every slice: im_att.0 BasicConv 1×1, im_att.1 Conv
// 1×1 with bias whose epilogue is the sigmoid, then the broadcast product.
std::string excite(Builder& b, const std::string& p, const std::string& volume, const Level& f) {
  const int c = b.get(volume).channels;
  const std::string g0 =
      basicConv(b, p + ".im_att.0", "", f.feature, f.channels, f.channels, kAct, 1);
  const std::string g =
      conv(b, p + ".im_att.1", g0, {},
           {p + ".im_att.1", "", true, f.channels, c, 1, 1, Activation::kSigmoid});
  LayerSpec mul;
  mul.name = p;
  mul.kind = LayerKind::kMultiply;
  mul.inputs = {volume, g};
  mul.outputs = {p};
  mul.cin = mul.cout = c;
  const TensorSpec& v = b.get(volume);
  if (b.get(g).scale != v.scale) throw std::logic_error(p + ": guide and volume scales differ");
  return b.add(std::move(mul), v.scale, v.depth);
}

// cat(up, skip) → concat (1×1×1) → excitation → two 3×3×3 convs.
std::string upLevel(Builder& b, const std::string& p, const std::string& x, const std::string& skip,
                    int cin, int cout, const char* up, const char* concat, const char* gce,
                    const char* agg, const Level& f) {
  const TensorSpec& s = b.get(skip);
  const std::string cat = b.declare(p + "." + concat + ".cat", 2 * cout, s.scale, s.depth);
  deconv3d(b, p + "." + up, x, cin, cout, true, cat, 0);
  resize(b, p + "." + concat + ".skip", skip, cat, cout, s.scale);
  std::string y = conv3d(b, p + "." + concat, cat, 2 * cout, cout, 1);
  y = excite(b, p + "." + gce, y, f);
  y = conv3d(b, p + "." + agg + ".0", y, cout, cout);
  return conv3d(b, p + "." + agg + ".1", y, cout, cout);
}

// One hourglass (c = 8) from `in` to `out` (1 × D): excitation and convs down to 1/32 and
// D/8, back up with the skips at 1/16 and 1/8, upconv3 to one channel at 1/4.
void hourglass(Builder& b, const std::string& p, const std::string& in, const std::string& out) {
  const int c = kCostChannels;
  const std::string x4 = conv3d(b, p + ".conv0", excite(b, p + ".gce_4", in, kLevels[0]), c, c);
  std::string x = conv3d(b, p + ".downconv1", x4, c, 2 * c, 3, 2);
  const std::string x8 =
      conv3d(b, p + ".conv1", excite(b, p + ".gce_8", x, kLevels[1]), 2 * c, 2 * c);
  x = conv3d(b, p + ".downconv2", x8, 2 * c, 4 * c, 3, 2);
  const std::string x16 =
      conv3d(b, p + ".conv2", excite(b, p + ".gce_16", x, kLevels[2]), 4 * c, 4 * c);
  x = conv3d(b, p + ".downconv3", x16, 4 * c, 6 * c, 3, 2);
  const std::string x32 =
      conv3d(b, p + ".conv3", excite(b, p + ".gce_32", x, kLevels[3]), 6 * c, 6 * c);
  const std::string u16 =
      upLevel(b, p, x32, x16, 6 * c, 4 * c, "upconv1", "concat1", "gce_16_up", "agg1", kLevels[2]);
  const std::string u8 =
      upLevel(b, p, u16, x8, 4 * c, 2 * c, "upconv2", "concat2", "gce_8_up", "agg2", kLevels[1]);
  deconv3d(b, p + ".upconv3", u8, 2 * c, 1, false, out);
}

}  // namespace

Graph buildBanet3dGraph(int num_disp) {
  if (num_disp <= 0 || num_disp % 8 != 0)
    throw std::invalid_argument("BANet-3D needs a positive multiple of 8 disparity planes, not " +
                                std::to_string(num_disp));
  BilateralNetwork n;
  n.network = "banet-3d";
  n.front = {48, 32, 48, kAct, kDeconvKernel, true};
  n.attention_inputs[0] = 96;
  n.attention_inputs[1] = 64;
  n.attention_inputs[2] = 192;
  n.attention_width = 64;
  n.cost_channels = kCostChannels;
  n.cost_depth = num_disp;
  n.upsampling = {96, 32, 32, kAct, kDeconvKernel};
  n.cost_volume = [num_disp](Builder& b) { costVolume(b, num_disp); };
  n.aggregation = hourglass;
  return buildBilateralNetwork(n, num_disp);
}

}  // namespace banet::model
