#include "host/model/banet2d_graph.h"

#include "host/model/graph_builder.h"

namespace banet::model {
namespace {

using ops::Activation;
constexpr Activation kAct = Activation::kRelu6;  // every BasicConv of BANet-2D
constexpr int kDeconvKernel = 3;                 // its BasicDeconvs: k3, output padding 1

// The aggregation's MV2 (expansion 4): pwconv.{0,1}, dwconv.{0,1}, pwliner.{0,1}.
std::string mobileV2(Builder& b, const std::string& p, const std::string& in, int cin, int cout,
                     int stride) {
  const int hidden = cin * 4;
  const std::string pw =
      conv(b, p + ".pwconv", in, {},
           {p + ".pwconv.0", p + ".pwconv.1", false, cin, hidden, 1, 1, Activation::kRelu6});
  const std::string dw = depthwise(
      b, p + ".dwconv", pw,
      {p + ".dwconv.0", p + ".dwconv.1", false, hidden, hidden, 3, stride, Activation::kRelu6});
  const bool skip = stride == 1 && cin == cout;
  return conv(b, p + ".pwliner", dw, p,
              {p + ".pwliner.0", p + ".pwliner.1", false, hidden, cout, 1, 1, Activation::kNone}, 0,
              skip ? in : std::string());
}

std::string mobileV2Stack(Builder& b, const std::string& p, std::string x, int c, int count) {
  for (int i = 0; i < count; ++i) x = mobileV2(b, p + "." + std::to_string(i), x, c, c, 1);
  return x;
}

// build_cv: BasicConv 64→32 and desc 1×1 (bias) on both F4, correlation, then cost_stem.
void costVolume(Builder& b, int num_disp) {
  std::vector<std::string> desc;
  for (const std::string side : {"left", "right"}) {
    const std::string x = basicConv(b, "build_cv.conv", side, "f4_" + side, 64, 32, kAct);
    desc.push_back(conv(b, tag("build_cv.desc", side), x, {},
                        {"build_cv.desc", "", true, 32, 32, 1, 1, Activation::kNone}));
  }
  LayerSpec corr;
  corr.name = "build_cv.corr";
  corr.kind = LayerKind::kCorrelation;
  corr.inputs = desc;
  corr.outputs = {"corr"};
  corr.weight = "build_cv.reduce_mean.weight";
  corr.cin = 32;
  corr.cout = num_disp;
  b.add(std::move(corr), 4);
  basicConv(b, "cost_stem", "", "corr", num_disp, 32, kAct, 3, 1, "cv");
}

// x ⊙ G(feat): im_att.0 BasicConv 1×1, im_att.1 Conv 1×1 with bias, no sigmoid.
std::string imageGuide(Builder& b, const std::string& p, const std::string& x,
                       const std::string& feat, int feat_ch, int c) {
  const std::string g0 = basicConv(b, p + ".im_att.0", "", feat, feat_ch, feat_ch, kAct, 1);
  const std::string g = conv(b, p + ".im_att.1", g0, {},
                             {p + ".im_att.1", "", true, feat_ch, c, 1, 1, Activation::kNone});
  LayerSpec mul;
  mul.name = p;
  mul.kind = LayerKind::kMultiply;
  mul.inputs = {x, g};
  mul.outputs = {p};
  mul.cin = mul.cout = c;
  return b.add(std::move(mul), b.get(x).scale);
}

// One aggregation branch (c = 32, expansion 4) on `in`, writing `out` (num_disp ch).
void aggregation(Builder& b, const std::string& p, const std::string& in, const std::string& out,
                 int num_disp) {
  const int c = 32;
  std::string x = mobileV2Stack(b, p + ".conv0", in, c, 4);
  x = imageGuide(b, p + ".att0", x, "f4_left", 64, c);
  std::string a = mobileV2(b, p + ".conv1", x, c, 2 * c, 2);
  a = mobileV2Stack(b, p + ".conv2", a, 2 * c, 6);
  a = imageGuide(b, p + ".att2", a, "f8_left", 64, 2 * c);
  std::string m = mobileV2(b, p + ".conv3", a, 2 * c, 4 * c, 2);
  m = mobileV2Stack(b, p + ".conv4", m, 4 * c, 8);
  m = imageGuide(b, p + ".att4", m, "f16_left", 192, 4 * c);
  // u = ReLU(BN(ConvT(m)) + redir2(a)), v = ReLU(BN(ConvT(u)) + redir1(x)).
  const std::string r2 = mobileV2(b, p + ".redir2", a, 2 * c, 2 * c, 1);
  const std::string u =
      deconv(b, p + ".conv5", m, {},
             {p + ".conv5.0", p + ".conv5.1", false, 4 * c, 2 * c, 3, 2, Activation::kRelu}, 0, r2);
  const std::string r1 = mobileV2(b, p + ".redir1", x, c, c, 1);
  const std::string v =
      deconv(b, p + ".conv6", u, {},
             {p + ".conv6.0", p + ".conv6.1", false, 2 * c, c, 3, 2, Activation::kRelu}, 0, r1);
  conv(b, p + ".conv_final", v, out,
       {p + ".conv_final", "", true, c, num_disp, 1, 1, Activation::kNone});
}

}  // namespace

Graph buildBanet2dGraph(int num_disp) {
  BilateralNetwork n;
  n.network = "banet-2d";
  n.front = {32, 16, 32, kAct, kDeconvKernel, false};
  n.attention_inputs[0] = 64;
  n.attention_inputs[1] = 64;
  n.attention_inputs[2] = 192;
  n.attention_width = 32;
  n.cost_channels = 32;
  n.upsampling = {64, 16, 32, kAct, kDeconvKernel};
  n.cost_volume = [num_disp](Builder& b) { costVolume(b, num_disp); };
  n.aggregation = [num_disp](Builder& b, const std::string& p, const std::string& in,
                             const std::string& out) { aggregation(b, p, in, out, num_disp); };
  return buildBilateralNetwork(n, num_disp);
}

}  // namespace banet::model
