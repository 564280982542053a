#include "host/model/banet2d_graph.h"

#include <stdexcept>

namespace banet::model {
namespace {

using ops::Activation;

// Grows a Graph: declares tensors, appends layers and checks that every layer reads
// declared tensors and writes where its channels fit at the right scale.
class Builder {
 public:
  explicit Builder(Graph& graph) : g_(graph) {}

  std::string declare(const std::string& name, int channels, int scale) {
    if (find(name) != nullptr) throw std::logic_error("tensor declared twice: " + name);
    g_.tensors.push_back({name, channels, scale});
    return name;
  }
  const TensorSpec& get(const std::string& name) const {
    if (const TensorSpec* t = find(name)) return *t;
    throw std::logic_error("layer reads undeclared tensor " + name);
  }
  // Appends `layer`, whose output is at `scale`; declares outputs that are new with the
  // layer's channel count. Returns the name of its first output.
  std::string add(LayerSpec layer, int scale) {
    for (const auto& in : layer.inputs) get(in);
    for (const auto& l : g_.layers)
      if (l.name == layer.name) throw std::logic_error("layer name used twice: " + layer.name);
    for (const auto& out : layer.outputs) {
      if (find(out) == nullptr) declare(out, layer.cout, scale);
      const TensorSpec& t = get(out);
      if (t.scale != scale || layer.out_offset + layer.cout > t.channels)
        throw std::logic_error("layer " + layer.name + " does not fit its output " + out);
    }
    if (!layer.residual.empty()) {
      const TensorSpec& r = get(layer.residual);
      if (r.scale != scale || r.channels != layer.cout)
        throw std::logic_error("residual of " + layer.name + " has the wrong shape");
    }
    g_.layers.push_back(std::move(layer));
    return g_.layers.back().outputs.front();
  }

 private:
  const TensorSpec* find(const std::string& name) const {
    for (const auto& t : g_.tensors)
      if (t.name == name) return &t;
    return nullptr;
  }
  Graph& g_;
};

// A weighted layer: keys <key>.weight (and <key>.bias), BatchNorm <bn>.* folded in.
struct Conv {
  std::string key;
  std::string bn;  // empty: no BatchNorm
  bool bias = false;
  int cin = 0, cout = 0, k = 3, stride = 1;
  Activation act = Activation::kNone;
};

// "name" for the shared parts, "name[left]" for the per-image feature net and stems.
std::string tag(const std::string& name, const std::string& side) {
  return side.empty() ? name : name + "[" + side + "]";
}

LayerSpec weighted(LayerKind kind, const std::string& name, const std::string& in,
                   const std::string& out, const Conv& c, int offset, const std::string& res) {
  LayerSpec l;
  l.name = name;
  l.kind = kind;
  l.inputs = {in};
  l.outputs = {out.empty() ? name : out};
  l.out_offset = offset;
  l.residual = res;
  l.weight = c.key + ".weight";
  l.bias = c.bias ? c.key + ".bias" : "";
  l.bn = c.bn;
  l.cin = c.cin;
  l.cout = c.cout;
  l.ksize = c.k;
  l.stride = c.stride;
  l.act = c.act;
  return l;
}

// Dense conv; 1×1 stride-1 ones go to the register-tiled pointwise op.
std::string conv(Builder& b, const std::string& name, const std::string& in, const std::string& out,
                 const Conv& c, int offset = 0, const std::string& residual = {}) {
  const LayerKind kind = c.k == 1 && c.stride == 1 ? LayerKind::kPointwise : LayerKind::kConv;
  return b.add(weighted(kind, name, in, out, c, offset, residual), b.get(in).scale * c.stride);
}

std::string depthwise(Builder& b, const std::string& name, const std::string& in, const Conv& c) {
  return b.add(weighted(LayerKind::kDepthwise, name, in, {}, c, 0, {}), b.get(in).scale * c.stride);
}

// Transposed conv, stride 2: twice the input size.
std::string deconv(Builder& b, const std::string& name, const std::string& in,
                   const std::string& out, const Conv& c, int offset = 0,
                   const std::string& residual = {}) {
  return b.add(weighted(LayerKind::kDeconv, name, in, out, c, offset, residual),
               b.get(in).scale / 2);
}

// Bilinear resize of `in` into `out` at `offset` and `scale`; at the input's own scale it
// is an exact copy, which is how a tensor that is also used elsewhere enters a concat.
void resize(Builder& b, const std::string& name, const std::string& in, const std::string& out,
            int offset, int scale) {
  LayerSpec l;
  l.name = name;
  l.kind = LayerKind::kResize;
  l.inputs = {in};
  l.outputs = {out};
  l.out_offset = offset;
  l.cin = l.cout = b.get(in).channels;
  b.add(std::move(l), scale);
}

std::string basicConv(Builder& b, const std::string& p, const std::string& side,
                      const std::string& in, int cin, int cout, int k = 3, int stride = 1,
                      const std::string& out = {}, int offset = 0) {
  return conv(b, tag(p, side), in, out,
              {p + ".conv", p + ".bn", false, cin, cout, k, stride, Activation::kRelu6}, offset);
}

std::string basicDeconv(Builder& b, const std::string& p, const std::string& side,
                        const std::string& in, int cin, int cout, const std::string& out,
                        int offset) {
  return deconv(b, tag(p, side), in, out,
                {p + ".conv", p + ".bn", false, cin, cout, 3, 2, Activation::kRelu6}, offset);
}

// timm InvertedResidual (expansion 6): conv_pw/bn1/ReLU6, conv_dw/bn2/ReLU6, conv_pwl/bn3.
std::string invertedResidual(Builder& b, const std::string& p, const std::string& side,
                             const std::string& in, int cin, int cout, int stride) {
  const int hidden = cin * 6;
  const std::string pw =
      conv(b, tag(p + ".conv_pw", side), in, {},
           {p + ".conv_pw", p + ".bn1", false, cin, hidden, 1, 1, Activation::kRelu6});
  const std::string dw =
      depthwise(b, tag(p + ".conv_dw", side), pw,
                {p + ".conv_dw", p + ".bn2", false, hidden, hidden, 3, stride, Activation::kRelu6});
  const bool skip = stride == 1 && cin == cout;
  return conv(b, tag(p + ".conv_pwl", side), dw, tag(p, side),
              {p + ".conv_pwl", p + ".bn3", false, hidden, cout, 1, 1, Activation::kNone}, 0,
              skip ? in : std::string());
}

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

// DeconvLayer: BasicDeconv cin→cout into a 2·cout concat, the skip copied behind it, then
// BasicConv 2·cout→2·cout 3×3.
std::string deconvLayer(Builder& b, const std::string& p, const std::string& side,
                        const std::string& in, const std::string& skip, int cin, int cout,
                        const std::string& out = {}) {
  const std::string cat = b.declare(tag(p + ".cat", side), 2 * cout, b.get(in).scale / 2);
  basicDeconv(b, p + ".deconv", side, in, cin, cout, cat, 0);
  resize(b, tag(p + ".skip", side), skip, cat, cout, b.get(skip).scale);
  return basicConv(b, p + ".concat", side, cat, 2 * cout, 2 * cout, 3, 1, out);
}

// MobileNetV2-1.0 (timm) to x32, then the upsampling path; writes f16_<side>, f8_<side> and
// f4_<side> channels 0..31 (the stem writes 32..63).
void featureNet(Builder& b, const std::string& side, const std::string& image) {
  const std::string x1 =
      conv(b, tag("fnet.conv_stem", side), image, {},
           {"fnet.conv_stem", "fnet.bn1", false, 3, 32, 3, 2, Activation::kRelu6});
  // timm DepthwiseSeparableConv: conv_dw/bn1/ReLU6, conv_pw/bn2, no skip (32 → 16).
  const std::string p0 = "fnet.block0.0";
  const std::string dw =
      depthwise(b, tag(p0 + ".conv_dw", side), x1,
                {p0 + ".conv_dw", p0 + ".bn1", false, 32, 32, 3, 1, Activation::kRelu6});
  std::string x = conv(b, tag(p0 + ".conv_pw", side), dw, tag(p0, side),
                       {p0 + ".conv_pw", p0 + ".bn2", false, 32, 16, 1, 1, Activation::kNone});

  // The authors keep blocks[3:5] as block3, so its two stages keep the names 3 and 4.
  struct Stage {
    const char* prefix;
    int blocks, cout, stride;
  };
  const Stage stages[] = {{"fnet.block1", 2, 24, 2},
                          {"fnet.block2", 3, 32, 2},
                          {"fnet.block3.3", 4, 64, 2},
                          {"fnet.block3.4", 3, 96, 1},
                          {"fnet.block4", 3, 160, 2}};
  int c = 16;
  std::vector<std::string> ends;  // x4, x8, x16 (after block3.4), x32
  for (const Stage& s : stages) {
    for (int i = 0; i < s.blocks; ++i) {
      x = invertedResidual(b, std::string(s.prefix) + "." + std::to_string(i), side, x, c, s.cout,
                           i == 0 ? s.stride : 1);
      c = s.cout;
    }
    if (std::string(s.prefix) != "fnet.block3.3") ends.push_back(x);
  }
  const std::string f16 =
      deconvLayer(b, "fnet.deconv32_16", side, ends[3], ends[2], 160, 96, "f16_" + side);
  const std::string f8 =
      deconvLayer(b, "fnet.deconv16_8", side, f16, ends[1], 192, 32, "f8_" + side);
  const std::string y4 = deconvLayer(b, "fnet.deconv8_4", side, f8, ends[0], 64, 24);
  const std::string f4 = b.declare("f4_" + side, 64, 4);
  basicConv(b, "fnet.conv4", side, y4, 48, 32, 3, 1, f4, 0);
}

// stem_2 → s2_<side> (16 ch, 1/2), stem_4 → f4_<side> channels 32..63.
void stems(Builder& b, const std::string& side, const std::string& image) {
  const std::string s = basicConv(b, "stem_2.0", side, image, 3, 16, 3, 2);
  const std::string s2 = basicConv(b, "stem_2.1", side, s, 16, 16, 3, 1, "s2_" + side);
  const std::string s4 = basicConv(b, "stem_4.0", side, s2, 16, 32, 3, 2);
  basicConv(b, "stem_4.1", side, s4, 32, 32, 3, 1, "f4_" + side, 32);
}

// build_cv: BasicConv 64→32 and desc 1×1 (bias) on both F4, correlation, then cost_stem.
void costVolume(Builder& b, int num_disp) {
  std::vector<std::string> desc;
  for (const std::string side : {"left", "right"}) {
    const std::string x = basicConv(b, "build_cv.conv", side, "f4_" + side, 64, 32);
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
  basicConv(b, "cost_stem", "", "corr", num_disp, 32, 3, 1, "cv");
}

// spa_att: three BasicConvs on F4/F8/F16, the coarse two resized to 1/4 into one concat,
// lastconv, attn 5×5 + sigmoid → attn.
void spatialAttention(Builder& b) {
  const std::string cat = b.declare("spa_att.cat", 96, 4);
  basicConv(b, "spa_att.conv0", "", "f4_left", 64, 32, 3, 1, cat, 0);
  const std::string a8 = basicConv(b, "spa_att.conv1", "", "f8_left", 64, 32);
  const std::string a16 = basicConv(b, "spa_att.conv2", "", "f16_left", 192, 32);
  resize(b, "spa_att.resize1", a8, cat, 32, 4);
  resize(b, "spa_att.resize2", a16, cat, 64, 4);
  const std::string l0 = basicConv(b, "spa_att.lastconv.0", "", cat, 96, 32);
  const std::string l1 = conv(b, "spa_att.lastconv.1", l0, {},
                              {"spa_att.lastconv.1", "", true, 32, 32, 1, 1, Activation::kNone});
  conv(b, "spa_att.attn", l1, "attn",
       {"spa_att.attn", "", false, 32, 1, 5, 1, Activation::kSigmoid});
}

// x ⊙ G(feat): im_att.0 BasicConv 1×1, im_att.1 Conv 1×1 with bias, no sigmoid.
std::string imageGuide(Builder& b, const std::string& p, const std::string& x,
                       const std::string& feat, int feat_ch, int c) {
  const std::string g0 = basicConv(b, p + ".im_att.0", "", feat, feat_ch, feat_ch, 1);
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

// Fusion + soft-argmin → d0; spx_4, spx_2, spx.0 → up_logits; context upsampling.
void regressionAndUpsampling(Builder& b, int num_disp) {
  LayerSpec reg;
  reg.name = "regression";
  reg.kind = LayerKind::kRegression;
  reg.inputs = {"agg0", "agg1", "attn"};
  reg.outputs = {"d0"};
  reg.cin = num_disp;
  reg.cout = 1;
  b.add(std::move(reg), 4);

  std::string x = basicConv(b, "spx_4.0", "", "f4_left", 64, 32);
  x = basicConv(b, "spx_4.1", "", x, 32, 32);
  x = deconvLayer(b, "spx_2", "", x, "s2_left", 32, 16);
  deconv(b, "spx.0", x, "up_logits", {"spx.0", "", true, 32, 9, 4, 2, Activation::kNone});

  LayerSpec up;
  up.name = "context_upsample";
  up.kind = LayerKind::kUpsample;
  up.inputs = {"d0", "up_logits"};
  up.outputs = {"disp_padded"};
  up.cin = 9;
  up.cout = 1;
  b.add(std::move(up), 1);
}

}  // namespace

const char* layerKindName(LayerKind kind) {
  switch (kind) {
    case LayerKind::kConv:
      return "conv";
    case LayerKind::kPointwise:
      return "pointwise";
    case LayerKind::kDepthwise:
      return "depthwise";
    case LayerKind::kDeconv:
      return "deconv";
    case LayerKind::kResize:
      return "resize";
    case LayerKind::kCorrelation:
      return "correlation";
    case LayerKind::kSplit:
      return "split";
    case LayerKind::kMultiply:
      return "multiply";
    case LayerKind::kRegression:
      return "regression";
    case LayerKind::kUpsample:
      return "upsample";
    case LayerKind::kExpandDepthwise:
      return "expand_depthwise";
  }
  return "unknown";
}

const char* stageName(Stage stage) {
  switch (stage) {
    case Stage::kFeatures:
      return "features";
    case Stage::kCorrelation:
      return "correlation";
    case Stage::kAttention:
      return "attention";
    case Stage::kDetailAggregation:
      return "detail_aggregation";
    case Stage::kSmoothAggregation:
      return "smooth_aggregation";
    case Stage::kRegressionUpsample:
      return "regression_upsample";
  }
  return "unknown";
}

Stage stageOfLabel(const std::string& label) {
  // Layer names start with the checkpoint prefix of their module (see the builders above).
  const struct {
    const char* prefix;
    Stage stage;
  } prefixes[] = {{"fnet.", Stage::kFeatures},
                  {"stem_", Stage::kFeatures},
                  {"build_cv.", Stage::kCorrelation},
                  {"cost_stem", Stage::kCorrelation},
                  {"spa_att.", Stage::kAttention},
                  {"bilateral_split", Stage::kAttention},
                  {"cost_agg0.", Stage::kDetailAggregation},
                  {"cost_agg1.", Stage::kSmoothAggregation}};
  for (const auto& p : prefixes)
    if (label.rfind(p.prefix, 0) == 0) return p.stage;
  return Stage::kRegressionUpsample;
}

const TensorSpec& Graph::tensor(const std::string& name) const {
  for (const auto& t : tensors)
    if (t.name == name) return t;
  throw std::out_of_range("no tensor named " + name);
}

Graph buildBanet2dGraph(int num_disp) {
  Graph g;
  Builder b(g);
  g.left_input = b.declare("left_padded", 3, 1);
  g.right_input = b.declare("right_padded", 3, 1);
  for (const std::string side : {"left", "right"}) {
    const std::string& image = side == "left" ? g.left_input : g.right_input;
    featureNet(b, side, image);
    stems(b, side, image);
  }
  costVolume(b, num_disp);
  spatialAttention(b);

  LayerSpec split;
  split.name = "bilateral_split";
  split.kind = LayerKind::kSplit;
  split.inputs = {"cv", "attn"};
  split.outputs = {"cv_detail", "cv_smooth"};
  split.cin = split.cout = 32;
  b.add(std::move(split), 4);
  aggregation(b, "cost_agg0", "cv_detail", "agg0", num_disp);
  aggregation(b, "cost_agg1", "cv_smooth", "agg1", num_disp);

  regressionAndUpsampling(b, num_disp);
  g.output = "disp_padded";
  g.attention = "attn";
  return g;
}

}  // namespace banet::model
