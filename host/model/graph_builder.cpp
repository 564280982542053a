#include "host/model/graph_builder.h"

#include <stdexcept>

namespace banet::model {

using ops::Activation;

std::string Builder::declare(const std::string& name, int channels, int scale, int depth) {
  if (find(name) != nullptr) throw std::logic_error("tensor declared twice: " + name);
  g_.tensors.push_back({name, channels, scale, depth});
  return name;
}

const TensorSpec& Builder::get(const std::string& name) const {
  if (const TensorSpec* t = find(name)) return *t;
  throw std::logic_error("layer reads undeclared tensor " + name);
}

std::string Builder::add(LayerSpec layer, int scale, int depth) {
  for (const auto& in : layer.inputs) get(in);
  for (const auto& l : g_.layers)
    if (l.name == layer.name) throw std::logic_error("layer name used twice: " + layer.name);
  for (const auto& out : layer.outputs) {
    if (find(out) == nullptr) declare(out, layer.cout, scale, depth);
    const TensorSpec& t = get(out);
    if (t.scale != scale || t.depth != depth || layer.out_offset + layer.cout > t.channels)
      throw std::logic_error("layer " + layer.name + " does not fit its output " + out);
  }
  if (!layer.residual.empty()) {
    const TensorSpec& r = get(layer.residual);
    if (r.scale != scale || r.depth != depth || r.channels != layer.cout)
      throw std::logic_error("residual of " + layer.name + " has the wrong shape");
  }
  if (!layer.inputs.empty()) layer.depth = get(layer.inputs.front()).depth;
  layer.out_depth = depth;
  layer.stage = stage_;
  g_.layers.push_back(std::move(layer));
  return g_.layers.back().outputs.front();
}

const TensorSpec* Builder::find(const std::string& name) const {
  for (const auto& t : g_.tensors)
    if (t.name == name) return &t;
  return nullptr;
}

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

namespace {

// timm InvertedResidual (expansion 6): conv_pw/bn1/ReLU6, conv_dw/bn2/ReLU6, conv_pwl/bn3.
std::string invertedResidual(Builder& b, const std::string& p, const std::string& side,
                             const std::string& in, int cin, int cout, int stride,
                             const std::string& out) {
  const int hidden = cin * 6;
  const std::string pw =
      conv(b, tag(p + ".conv_pw", side), in, {},
           {p + ".conv_pw", p + ".bn1", false, cin, hidden, 1, 1, Activation::kRelu6});
  const std::string dw =
      depthwise(b, tag(p + ".conv_dw", side), pw,
                {p + ".conv_dw", p + ".bn2", false, hidden, hidden, 3, stride, Activation::kRelu6});
  const bool skip = stride == 1 && cin == cout;
  return conv(b, tag(p + ".conv_pwl", side), dw, out.empty() ? tag(p, side) : out,
              {p + ".conv_pwl", p + ".bn3", false, hidden, cout, 1, 1, Activation::kNone}, 0,
              skip ? in : std::string());
}

}  // namespace

std::string conv(Builder& b, const std::string& name, const std::string& in, const std::string& out,
                 const Conv& c, int offset, const std::string& residual) {
  const LayerKind kind = c.k == 1 && c.stride == 1 ? LayerKind::kPointwise : LayerKind::kConv;
  return b.add(weighted(kind, name, in, out, c, offset, residual), b.get(in).scale * c.stride);
}

std::string depthwise(Builder& b, const std::string& name, const std::string& in, const Conv& c) {
  return b.add(weighted(LayerKind::kDepthwise, name, in, {}, c, 0, {}), b.get(in).scale * c.stride);
}

std::string deconv(Builder& b, const std::string& name, const std::string& in,
                   const std::string& out, const Conv& c, int offset, const std::string& residual) {
  return b.add(weighted(LayerKind::kDeconv, name, in, out, c, offset, residual),
               b.get(in).scale / 2);
}

void resize(Builder& b, const std::string& name, const std::string& in, const std::string& out,
            int offset, int scale) {
  const TensorSpec& t = b.get(in);
  if (t.depth != 1 && scale != t.scale)
    throw std::logic_error("resize " + name + ": a volume is only copied, not resized");
  LayerSpec l;
  l.name = name;
  l.kind = LayerKind::kResize;
  l.inputs = {in};
  l.outputs = {out};
  l.out_offset = offset;
  l.cin = l.cout = t.channels;
  b.add(std::move(l), scale, t.depth);
}

std::string basicConv(Builder& b, const std::string& p, const std::string& side,
                      const std::string& in, int cin, int cout, Activation act, int k, int stride,
                      const std::string& out, int offset) {
  return conv(b, tag(p, side), in, out, {p + ".conv", p + ".bn", false, cin, cout, k, stride, act},
              offset);
}

std::string basicDeconv(Builder& b, const std::string& p, const std::string& side,
                        const std::string& in, int cin, int cout, Activation act, int k,
                        const std::string& out, int offset) {
  return deconv(b, tag(p, side), in, out, {p + ".conv", p + ".bn", false, cin, cout, k, 2, act},
                offset);
}

std::string deconvLayer(Builder& b, const std::string& p, const std::string& side,
                        const std::string& in, const std::string& skip, int cin, int cout,
                        Activation act, int deconv_k, const std::string& out) {
  const std::string cat = b.declare(tag(p + ".cat", side), 2 * cout, b.get(in).scale / 2);
  basicDeconv(b, p + ".deconv", side, in, cin, cout, act, deconv_k, cat, 0);
  resize(b, tag(p + ".skip", side), skip, cat, cout, b.get(skip).scale);
  return basicConv(b, p + ".concat", side, cat, 2 * cout, 2 * cout, act, 3, 1, out);
}

std::vector<std::string> mobileNetV2(Builder& b, const std::string& side, const std::string& image,
                                     const std::string& x32_name) {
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
  struct Blocks {
    const char* prefix;
    int blocks, cout, stride;
  };
  const Blocks stages[] = {{"fnet.block1", 2, 24, 2},
                           {"fnet.block2", 3, 32, 2},
                           {"fnet.block3.3", 4, 64, 2},
                           {"fnet.block3.4", 3, 96, 1},
                           {"fnet.block4", 3, 160, 2}};
  int c = 16;
  std::vector<std::string> ends;  // x4, x8, x16 (after block3.4), x32
  for (const Blocks& s : stages) {
    const bool last_stage = &s == &stages[4];
    for (int i = 0; i < s.blocks; ++i) {
      const bool last = last_stage && i == s.blocks - 1;
      x = invertedResidual(b, std::string(s.prefix) + "." + std::to_string(i), side, x, c, s.cout,
                           i == 0 ? s.stride : 1, last ? x32_name : std::string());
      c = s.cout;
    }
    if (std::string(s.prefix) != "fnet.block3.3") ends.push_back(x);
  }
  return ends;
}

void imageFront(Builder& b, const std::string& side, const std::string& image,
                const ImageFront& f) {
  const std::vector<std::string> ends =  // x4, x8, x16, x32
      mobileNetV2(b, side, image, f.name_x32 ? "f32_" + side : std::string());
  const std::string f16 = deconvLayer(b, "fnet.deconv32_16", side, ends[3], ends[2], 160, 96, f.act,
                                      f.deconv_k, "f16_" + side);
  const std::string f8 = deconvLayer(b, "fnet.deconv16_8", side, f16, ends[1], 192, 32, f.act,
                                     f.deconv_k, "f8_" + side);
  const std::string y4 =
      deconvLayer(b, "fnet.deconv8_4", side, f8, ends[0], 64, 24, f.act, f.deconv_k);
  const std::string f4 = b.declare("f4_" + side, f.conv4_out + f.s4, 4);
  basicConv(b, "fnet.conv4", side, y4, 48, f.conv4_out, f.act, 3, 1, f4, 0);

  const std::string s = basicConv(b, "stem_2.0", side, image, 3, f.s2, f.act, 3, 2);
  const std::string s2 = basicConv(b, "stem_2.1", side, s, f.s2, f.s2, f.act, 3, 1, "s2_" + side);
  const std::string s4 = basicConv(b, "stem_4.0", side, s2, f.s2, f.s4, f.act, 3, 2);
  basicConv(b, "stem_4.1", side, s4, f.s4, f.s4, f.act, 3, 1, f4, f.conv4_out);
}

void spatialAttention(Builder& b, const int (&in_channels)[3], int width, Activation act,
                      const std::string& out) {
  const std::string cat = b.declare("spa_att.cat", 3 * width, 4);
  basicConv(b, "spa_att.conv0", "", "f4_left", in_channels[0], width, act, 3, 1, cat, 0);
  const std::string a8 = basicConv(b, "spa_att.conv1", "", "f8_left", in_channels[1], width, act);
  const std::string a16 = basicConv(b, "spa_att.conv2", "", "f16_left", in_channels[2], width, act);
  resize(b, "spa_att.resize1", a8, cat, width, 4);
  resize(b, "spa_att.resize2", a16, cat, 2 * width, 4);
  const std::string l0 = basicConv(b, "spa_att.lastconv.0", "", cat, 3 * width, width, act);
  const std::string l1 =
      conv(b, "spa_att.lastconv.1", l0, {},
           {"spa_att.lastconv.1", "", true, width, width, 1, 1, Activation::kNone});
  conv(b, "spa_att.attn", l1, out,
       {"spa_att.attn", "", false, width, 1, 5, 1, Activation::kSigmoid});
}

void regressionAndUpsampling(Builder& b, int num_disp, const UpsamplingPath& path) {
  LayerSpec reg;
  reg.name = "regression";
  reg.kind = LayerKind::kRegression;
  reg.inputs = {"agg0", "agg1", "attn"};
  reg.outputs = {"d0", "confidence"};  // the second only when asked (Graph::optional_outputs)
  reg.cin = num_disp;
  reg.cout = 1;
  b.add(std::move(reg), 4);

  const int w = path.width;
  std::string x = basicConv(b, "spx_4.0", "", "f4_left", path.f4_channels, w, path.act);
  x = basicConv(b, "spx_4.1", "", x, w, w, path.act);
  x = deconvLayer(b, "spx_2", "", x, "s2_left", w, path.s2_channels, path.act, path.deconv_k);
  deconv(b, "spx.0", x, "up_logits",
         {"spx.0", "", true, 2 * path.s2_channels, 9, 4, 2, Activation::kNone});

  LayerSpec up;
  up.name = "context_upsample";
  up.kind = LayerKind::kUpsample;
  up.inputs = {"d0", "up_logits"};
  up.outputs = {"disp_padded"};
  up.cin = 9;
  up.cout = 1;
  b.add(std::move(up), 1);
}

Graph buildBilateralNetwork(const BilateralNetwork& n, int num_disp) {
  Graph g;
  g.network = n.network;
  Builder b(g);
  g.left_input = b.declare("left_padded", 3, 1);
  g.right_input = b.declare("right_padded", 3, 1);
  b.setStage(Stage::kFeatures);
  for (const std::string side : {"left", "right"})
    imageFront(b, side, side == "left" ? g.left_input : g.right_input, n.front);
  b.setStage(Stage::kCorrelation);
  n.cost_volume(b);
  b.setStage(Stage::kAttention);
  spatialAttention(b, n.attention_inputs, n.attention_width, n.front.act, "attn");

  LayerSpec split;
  split.name = "bilateral_split";
  split.kind = LayerKind::kSplit;
  split.inputs = {"cv", "attn"};
  split.outputs = {"cv_detail", "cv_smooth"};
  split.cin = split.cout = n.cost_channels;
  b.add(std::move(split), 4, n.cost_depth);
  b.setStage(Stage::kDetailAggregation);
  n.aggregation(b, "cost_agg0", "cv_detail", "agg0");
  b.setStage(Stage::kSmoothAggregation);
  n.aggregation(b, "cost_agg1", "cv_smooth", "agg1");

  b.setStage(Stage::kRegressionUpsample);
  regressionAndUpsampling(b, num_disp, n.upsampling);
  g.output = "disp_padded";
  // The full-resolution images and disparity take 4 lanes a pixel, not a whole block.
  for (TensorSpec& t : g.tensors)
    t.narrow = t.name == g.left_input || t.name == g.right_input || t.name == g.output;
  g.optional_outputs = {{"confidence", "confidence", true}, {"attention", "attn", false}};
  return g;
}

}  // namespace banet::model
