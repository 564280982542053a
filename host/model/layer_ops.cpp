#include "host/model/layer_ops.h"

#include <optional>
#include <stdexcept>

#include "host/ops/bilateral_split.h"
#include "host/ops/context_upsample.h"
#include "host/ops/conv2d.h"
#include "host/ops/conv3d.h"
#include "host/ops/conv_transpose2d.h"
#include "host/ops/conv_transpose3d.h"
#include "host/ops/correlation_volume.h"
#include "host/ops/deconv_context_upsample.h"
#include "host/ops/depthwise_conv.h"
#include "host/ops/depthwise_project.h"
#include "host/ops/disparity_regression.h"
#include "host/ops/elementwise.h"
#include "host/ops/expand_depthwise.h"
#include "host/ops/l2_normalize.h"
#include "host/ops/pointwise_conv.h"
#include "host/ops/resize_bilinear.h"

namespace banet::model {
namespace {

TensorShape weightShape(const LayerSpec& l) {
  switch (l.kind) {
    case LayerKind::kConv:
    case LayerKind::kPointwise:
    case LayerKind::kDepthwiseProject:  // its own weight is the projection's
      return {l.cout, l.cin, l.ksize, l.ksize};
    case LayerKind::kDepthwise:
    case LayerKind::kExpandDepthwise:  // its own weight is the depthwise conv's
      return {l.cout, 1, 3, 3};
    case LayerKind::kDeconv:
    case LayerKind::kDeconvUpsample:
      return {l.cin, l.cout, l.ksize, l.ksize};
    case LayerKind::kCorrelation:
      return {1, l.cin, 1, 1};
    case LayerKind::kConv3d:
      return {l.cout, l.cin, l.ksize, l.ksize, l.ksize};
    case LayerKind::kDeconv3d:
      return {l.cin, l.cout, l.ksize, l.ksize, l.ksize};
    default:
      throw std::logic_error(std::string("a ") + layerKindName(l.kind) + " layer has no weight");
  }
}

const char* const kBatchNormParts[] = {".weight", ".bias", ".running_mean", ".running_var"};

// Weight and bias of a conv-like layer with its BatchNorm folded in.
struct Folded {
  std::vector<float> weight, bias;
};

Folded readFolded(const LayerSpec& l, const WeightStore& store) {
  const TensorShape shape = weightShape(l);
  Folded f{store.values(l.weight, shape), {}};
  if (!l.bias.empty()) f.bias = store.values(l.bias, {l.cout});
  if (!l.bn.empty()) {
    const bool transposed = l.kind == LayerKind::kDeconv || l.kind == LayerKind::kDeconv3d ||
                            l.kind == LayerKind::kDeconvUpsample;
    const int axis = transposed ? 1 : 0;
    foldBatchNorm(f.weight, shape, axis, f.bias, readBatchNorm(store, l.bn, l.cout), l.bn);
  }
  return f;
}

// Conv-like ops share enqueue(in, out, Epilogue, label).
template <typename Op>
class EpilogueLayer : public LayerOp {
 public:
  template <typename... Args>
  explicit EpilogueLayer(Args&&... args) : op_(std::forward<Args>(args)...) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor* residual, int out_offset, const std::string& label) override {
    ops::Epilogue epi;
    epi.residual = residual;
    epi.channel_offset = out_offset;
    op_.enqueue(*in[0], *out[0], epi, label);
  }

 private:
  Op op_;
};

// The volume (C, D, H, W) of `channels` a tensor of `depth` slices holds
// (host/tensor/volume.h: one channel is D×H×W, more are C×(D·H)×W).
VolumeShape volumeOf(const DeviceTensor& t, int channels, int depth) {
  const Shape& s = t.shape();
  if (channels == 1) return {1, depth, s.h, s.w};
  return {s.c, depth, s.h / depth, s.w};
}

// The 3-D convs take the input's volume shape besides the epilogue.
template <typename Op>
class VolumeEpilogueLayer : public LayerOp {
 public:
  template <typename... Args>
  VolumeEpilogueLayer(int channels, int depth, Args&&... args)
      : channels_(channels), depth_(depth), op_(std::forward<Args>(args)...) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor* residual, int out_offset, const std::string& label) override {
    ops::Epilogue epi;
    epi.residual = residual;
    epi.channel_offset = out_offset;
    op_.enqueue(*in[0], volumeOf(*in[0], channels_, depth_), *out[0], epi, label);
  }

 private:
  int channels_, depth_;  // the input's
  Op op_;
};

class NormalizeLayer : public LayerOp {
 public:
  NormalizeLayer(runtime::Runtime& rt, int channels, const KernelConfig& config)
      : op_(rt, {channels}, config) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor*, int, const std::string& label) override {
    op_.enqueue(*in[0], *out[0], label);
  }

 private:
  ops::L2Normalize op_;
};

// ResizeBilinear is built for one output size: rebuilt when the input size changes.
class ResizeLayer : public LayerOp {
 public:
  ResizeLayer(runtime::Runtime& rt, const KernelConfig& config) : rt_(rt), config_(config) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor*, int out_offset, const std::string& label) override {
    const Shape& s = out[0]->shape();
    if (!op_ || op_->desc().out_h != s.h || op_->desc().out_w != s.w)
      op_.emplace(rt_, ops::ResizeBilinearDesc{s.h, s.w}, config_);
    ops::Epilogue epi;
    epi.channel_offset = out_offset;
    op_->enqueue(*in[0], *out[0], epi, label);
  }

 private:
  runtime::Runtime& rt_;
  KernelConfig config_;
  std::optional<ops::ResizeBilinear> op_;
};

// An op of two inputs and one output, no residual or offset: the correlation, the context
// upsampling, the fused upsampling head.
template <typename Op>
class TwoInputLayer : public LayerOp {
 public:
  template <typename... Args>
  explicit TwoInputLayer(Args&&... args) : op_(std::forward<Args>(args)...) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor*, int, const std::string& label) override {
    op_.enqueue(*in[0], *in[1], *out[0], label);
  }

 private:
  Op op_;
};

// A volume's split scales every slice by the same A.
class SplitLayer : public LayerOp {
 public:
  SplitLayer(runtime::Runtime& rt, int channels, int depth, const KernelConfig& config)
      : channels_(channels), depth_(depth), op_(rt, {channels}, config) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor*, int, const std::string& label) override {
    if (depth_ > 1)
      op_.enqueue(*in[0], volumeOf(*in[0], channels_, depth_), *in[1], *out[0], *out[1], label);
    else
      op_.enqueue(*in[0], *in[1], *out[0], *out[1], label);
  }

 private:
  int channels_, depth_;
  ops::BilateralSplit op_;
};

// A volume is multiplied by the same (2-D) guide in every slice.
class MultiplyLayer : public LayerOp {
 public:
  MultiplyLayer(runtime::Runtime& rt, int channels, int depth, const KernelConfig& config)
      : channels_(channels),
        depth_(depth),
        op_(rt, {ops::ElementwiseKind::kMultiply, ops::Activation::kNone}, config) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor*, int, const std::string& label) override {
    if (depth_ > 1)
      op_.enqueueBroadcast(*in[0], volumeOf(*in[0], channels_, depth_), *in[1], *out[0], label);
    else
      op_.enqueue(*in[0], *in[1], *out[0], label);
  }

 private:
  int channels_, depth_;
  ops::Elementwise op_;
};

class RegressionLayer : public LayerOp {
 public:
  RegressionLayer(runtime::Runtime& rt, int disparities, const KernelConfig& config)
      : op_(rt, {disparities}, config) {}
  void enqueue(const std::vector<const DeviceTensor*>& in, const std::vector<DeviceTensor*>& out,
               const DeviceTensor*, int, const std::string& label) override {
    // out[1], the confidence, is null unless a caller asked for it (Graph::optional_outputs).
    op_.enqueue(*in[0], *in[1], *in[2], *out[0], out.size() > 1 ? out[1] : nullptr, label);
  }

 private:
  ops::DisparityRegression op_;
};

}  // namespace

std::map<std::string, TensorShape> expectedWeights(const Graph& graph) {
  std::map<std::string, TensorShape> shapes;
  for (const LayerSpec& l : graph.layers) expectedWeights(l, shapes);
  return shapes;
}

void expectedWeights(const LayerSpec& l, std::map<std::string, TensorShape>& shapes) {
  auto add = [&](const std::string& key, const TensorShape& shape) {
    const auto [it, inserted] = shapes.emplace(key, shape);
    if (!inserted && it->second != shape)
      throw std::logic_error("layers disagree on the shape of " + key);
  };
  for (const LayerSpec& part : l.fused_before) expectedWeights(part, shapes);
  if (l.weight.empty()) return;
  add(l.weight, weightShape(l));
  if (!l.bias.empty()) add(l.bias, {l.cout});
  if (!l.bn.empty())
    for (const char* part : kBatchNormParts) add(l.bn + part, {l.cout});
}

std::unique_ptr<LayerOp> makeLayerOp(runtime::Runtime& rt, const LayerSpec& l,
                                     const WeightStore& store, const KernelConfig& config,
                                     NarrowTensors narrow) {
  if ((narrow.input && l.kind != LayerKind::kConv) ||
      (narrow.output && l.kind != LayerKind::kUpsample && l.kind != LayerKind::kDeconvUpsample))
    throw std::logic_error("a " + std::string(layerKindName(l.kind)) + " layer (" + l.name +
                           ") cannot take a narrow tensor");
  switch (l.kind) {
    case LayerKind::kConv: {
      const Folded f = readFolded(l, store);
      return std::make_unique<EpilogueLayer<ops::Conv2d>>(
          rt, ops::Conv2dDesc{l.cin, l.cout, l.ksize, l.stride, l.act, narrow.input}, f.weight,
          f.bias, config);
    }
    case LayerKind::kPointwise: {
      const Folded f = readFolded(l, store);
      return std::make_unique<EpilogueLayer<ops::PointwiseConv>>(
          rt, ops::PointwiseConvDesc{l.cin, l.cout, l.act}, f.weight, f.bias, config);
    }
    case LayerKind::kDepthwise: {
      const Folded f = readFolded(l, store);
      return std::make_unique<EpilogueLayer<ops::DepthwiseConv3x3>>(
          rt, ops::DepthwiseConvDesc{l.cout, l.stride, l.act}, f.weight, f.bias, config);
    }
    case LayerKind::kExpandDepthwise: {
      const LayerSpec& e = l.fused_before.at(0);
      const Folded fe = readFolded(e, store);
      const Folded fd = readFolded(l, store);
      return std::make_unique<EpilogueLayer<ops::ExpandDepthwise>>(
          rt, ops::ExpandDepthwiseDesc{e.cin, l.cout, l.stride, e.act, l.act}, fe.weight, fe.bias,
          fd.weight, fd.bias, config);
    }
    case LayerKind::kDepthwiseProject: {
      const LayerSpec& d = l.fused_before.at(0);
      const Folded fd = readFolded(d, store);
      const Folded fp = readFolded(l, store);
      return std::make_unique<EpilogueLayer<ops::DepthwiseProject>>(
          rt, ops::DepthwiseProjectDesc{l.cin, l.cout, d.stride, d.act, l.act}, fd.weight, fd.bias,
          fp.weight, fp.bias, config);
    }
    case LayerKind::kDeconv: {
      const Folded f = readFolded(l, store);
      return std::make_unique<EpilogueLayer<ops::ConvTranspose2d>>(
          rt, ops::ConvTranspose2dDesc{l.cin, l.cout, l.ksize, l.act}, f.weight, f.bias, config);
    }
    case LayerKind::kCorrelation: {
      // A volume output (BANet-3D) is the plain mean over the channels: one channel of D
      // slices, held as D channels (host/tensor/volume.h), as BANet-2D's D×H×W volume.
      const bool volume = l.out_depth > 1;
      const std::vector<float> mean =
          volume ? std::vector<float>(l.cin, 1.0f / l.cin) : store.values(l.weight, weightShape(l));
      return std::make_unique<TwoInputLayer<ops::CorrelationVolume>>(
          rt, ops::CorrelationVolumeDesc{l.cin, volume ? l.out_depth : l.cout}, mean, config);
    }
    case LayerKind::kResize:
      return std::make_unique<ResizeLayer>(rt, config);
    case LayerKind::kSplit:
      return std::make_unique<SplitLayer>(rt, l.cout, l.depth, config);
    case LayerKind::kMultiply:
      return std::make_unique<MultiplyLayer>(rt, l.cin, l.depth, config);
    case LayerKind::kRegression:
      return std::make_unique<RegressionLayer>(rt, l.cin, config);
    case LayerKind::kNormalize:
      return std::make_unique<NormalizeLayer>(rt, l.cin, config);
    case LayerKind::kConv3d: {
      const Folded f = readFolded(l, store);
      return std::make_unique<VolumeEpilogueLayer<ops::Conv3d>>(
          l.cin, l.depth, rt, ops::Conv3dDesc{l.cin, l.cout, l.ksize, l.stride, l.act}, f.weight,
          f.bias, config);
    }
    case LayerKind::kDeconv3d: {
      const Folded f = readFolded(l, store);
      return std::make_unique<VolumeEpilogueLayer<ops::ConvTranspose3d>>(
          l.cin, l.depth, rt, ops::ConvTranspose3dDesc{l.cin, l.cout, l.act}, f.weight, f.bias,
          config);
    }
    case LayerKind::kUpsample:
      return std::make_unique<TwoInputLayer<ops::ContextUpsample>>(rt, config, narrow.output);
    case LayerKind::kDeconvUpsample: {
      const Folded f = readFolded(l, store);
      return std::make_unique<TwoInputLayer<ops::DeconvContextUpsample>>(
          rt, ops::DeconvContextUpsampleDesc{l.cin, narrow.output}, f.weight, f.bias, config);
    }
  }
  throw std::logic_error("unknown layer kind");
}

}  // namespace banet::model
