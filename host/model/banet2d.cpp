#include "host/model/banet2d.h"

#include <map>

#include "host/model/layer_ops.h"
#include "host/model/tensor_plan.h"
#include "host/model/weight_store.h"
#include "host/ops/crop_output.h"

namespace banet::model {
namespace {

// D is baked into the weights: cost_stem reads D planes, each conv_final writes D.
void requireDisparities(const WeightStore& store, const std::map<std::string, std::string>& meta) {
  const int want = Banet2d::kDisparities;
  const std::string need = "; this BANet-2D needs D = " + std::to_string(want) + " (max_disp " +
                           std::to_string(Banet2d::kMaxDisparity) + ")";
  const struct {
    const char* key;
    std::size_t dim;
  } carriers[] = {{"cost_stem.conv.weight", 1},
                  {"cost_agg0.conv_final.weight", 0},
                  {"cost_agg1.conv_final.weight", 0}};
  for (const auto& c : carriers) {
    if (!store.contains(c.key)) continue;  // reported with the other missing keys
    const TensorShape& s = store.shape(c.key);
    if (s.size() == 4 && s[c.dim] != want)
      throw ModelFormatError("checkpoint is for D = " + std::to_string(s[c.dim]) +
                             " disparity planes (max_disp " + std::to_string(4 * s[c.dim]) +
                             "): " + c.key + " has shape " + shapeString(s) + need);
  }
  // tools/convert_checkpoint.py writes both into the header metadata.
  for (const auto& [key, value] :
       {std::pair<std::string, int>{"max_disp", Banet2d::kMaxDisparity}, {"num_disp", want}}) {
    const auto it = meta.find(key);
    if (it != meta.end() && it->second != std::to_string(value))
      throw ModelFormatError("checkpoint metadata says " + key + " = " + it->second + need);
  }
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidArgument("Banet2d: " + what);
}

}  // namespace

struct Banet2d::Impl {
  struct Bound {
    const LayerSpec* spec;
    std::vector<int> inputs, outputs;
    int residual = -1;
    std::shared_ptr<LayerOp> op;
  };

  Impl(runtime::Runtime& runtime, const KernelConfig& cfg, const Banet2dOptions& options)
      : rt(runtime),
        config(cfg),
        graph(buildBanet2dGraph(kDisparities)),
        left_input(runtime, cfg),
        right_input(runtime, cfg),
        crop(runtime, cfg) {
    for (std::size_t i = 0; i < graph.tensors.size(); ++i)
      index[graph.tensors[i].name] = static_cast<int>(i);
    for (const auto& name : options.keep) tensorIndex(name);  // rejects unknown names
    plan = planTensors(graph, options.keep, options.keep_all_tensors);
  }

  int tensorIndex(const std::string& name) const {
    const auto it = index.find(name);
    require(it != index.end(), "no tensor named '" + name + "'");
    return it->second;
  }

  void bind(const WeightStore& store) {
    // Left and right feature nets read the same keys: they share one op.
    std::map<std::string, std::shared_ptr<LayerOp>> by_weight;
    for (const LayerSpec& l : graph.layers) {
      Bound b{&l, {}, {}, -1, nullptr};
      for (const auto& in : l.inputs) b.inputs.push_back(tensorIndex(in));
      for (const auto& out : l.outputs) b.outputs.push_back(tensorIndex(out));
      if (!l.residual.empty()) b.residual = tensorIndex(l.residual);
      std::shared_ptr<LayerOp>& shared = by_weight[l.weight];
      if (l.weight.empty() || !shared) {
        b.op = makeLayerOp(rt, l, store, config);
        if (!l.weight.empty()) shared = b.op;
      } else {
        b.op = shared;
      }
      layers.push_back(std::move(b));
    }
  }

  void allocate(int padded_h, int padded_w) {
    slots.clear();
    bytes = 0;
    for (int i : plan.slot_tensor) {
      const TensorSpec& t = graph.tensors[i];
      slots.emplace_back(rt, Shape{t.channels, padded_h / t.scale, padded_w / t.scale}, config);
      bytes += slots.back().paddedElements() * config.storageBytes();
    }
  }

  DeviceTensor& tensor(int i) { return slots[plan.slot_of[i]]; }
  DeviceTensor& tensor(const std::string& name) { return tensor(tensorIndex(name)); }
  // A tensor whose values survive the pass, for intermediate().
  DeviceTensor& kept(const std::string& name) {
    const int i = tensorIndex(name);
    require(plan.kept[i], "tensor '" + name +
                              "' shares memory with later tensors; name it in "
                              "Banet2dOptions::keep to read it after compute()");
    require(!slots.empty(), "no intermediates before the first compute()");
    return tensor(i);
  }

  void run() {
    std::vector<const DeviceTensor*> in;
    std::vector<DeviceTensor*> out;
    for (const Bound& b : layers) {
      in.clear();
      out.clear();
      for (int i : b.inputs) in.push_back(&tensor(i));
      for (int i : b.outputs) out.push_back(&tensor(i));
      b.op->enqueue(in, out, b.residual >= 0 ? &tensor(b.residual) : nullptr, b.spec->out_offset,
                    b.spec->name);
    }
  }

  runtime::Runtime& rt;
  KernelConfig config;
  Graph graph;
  std::map<std::string, int> index;
  std::vector<Bound> layers;
  TensorPlan plan;
  std::vector<DeviceTensor> slots;  // per plan slot, allocated for the current size
  std::uint64_t bytes = 0;
  int width = 0, height = 0;                // of the last input
  ops::ImageInput left_input, right_input;  // one staging buffer each
  ops::CropOutput crop;
};

Banet2d::Banet2d(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Banet2d::Banet2d(Banet2d&&) noexcept = default;
Banet2d& Banet2d::operator=(Banet2d&&) noexcept = default;
Banet2d::~Banet2d() = default;

Banet2d Banet2d::load(runtime::Runtime& rt, const std::string& path, const KernelConfig& config,
                      const Banet2dOptions& options) {
  return load(rt, SafeTensors::fromFile(path), config, options);
}

Banet2d Banet2d::load(runtime::Runtime& rt, const SafeTensors& weights, const KernelConfig& config,
                      const Banet2dOptions& options) {
  const WeightStore store(weights);
  requireDisparities(store, weights.metadata());
  auto impl = std::make_unique<Impl>(rt, config, options);
  std::map<std::string, TensorShape> expected;
  for (const LayerSpec& l : impl->graph.layers) expectedWeights(l, expected);
  store.requireExactly(expected);
  impl->bind(store);
  return Banet2d(std::move(impl));
}

void Banet2d::compute(const ops::HostImage& left, const ops::HostImage& right, float* disparity,
                      std::ptrdiff_t stride_bytes) {
  require(left.width > 0 && left.height > 0, "image size " + std::to_string(left.width) + "x" +
                                                 std::to_string(left.height) + " is not positive");
  require(left.width == right.width && left.height == right.height,
          "left image is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
              ", right image is " + std::to_string(right.width) + "x" +
              std::to_string(right.height) + "; they must match");
  require(disparity != nullptr, "disparity output is null");
  require(stride_bytes >= static_cast<std::ptrdiff_t>(left.width * sizeof(float)),
          "disparity stride " + std::to_string(stride_bytes) + " is less than a row of " +
              std::to_string(left.width) + " floats");
  Impl& m = *impl_;
  const ops::ImagePadding pad = ops::imagePadding(left.width, left.height);
  const int ph = pad.paddedHeight(left.height), pw = pad.paddedWidth(left.width);
  if (m.slots.empty() || m.tensor(m.graph.left_input).shape().h != ph ||
      m.tensor(m.graph.left_input).shape().w != pw)
    m.allocate(ph, pw);
  m.left_input.enqueue(left, m.tensor(m.graph.left_input), "left_input");
  m.right_input.enqueue(right, m.tensor(m.graph.right_input), "right_input");
  m.run();
  m.crop.enqueue(m.tensor(m.graph.output), left.width, left.height, 0, "crop_output");
  m.crop.read(disparity, stride_bytes);  // the one wait of the pass
}

const Graph& Banet2d::graph() const {
  return impl_->graph;
}

const KernelConfig& Banet2d::config() const {
  return impl_->config;
}

std::vector<float> Banet2d::intermediate(const std::string& name) const {
  return download(impl_->rt, impl_->kept(name));
}

Shape Banet2d::intermediateShape(const std::string& name) const {
  return impl_->kept(name).shape();
}

std::uint64_t Banet2d::tensorBytes() const {
  return impl_->bytes;
}

}  // namespace banet::model
