#include "host/model/network.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <new>
#include <optional>
#include <string>

#include "host/model/banet2d_graph.h"
#include "host/model/banet3d_graph.h"
#include "host/model/layer_ops.h"
#include "host/model/tensor_plan.h"
#include "host/model/weight_store.h"
#include "host/ops/crop_output.h"
#include "host/ops/depthwise_project.h"
#include "host/ops/resize_bilinear.h"
#include "host/tensor/volume.h"

namespace banet::model {
namespace {

// BANet-2D bakes D into its weights: cost_stem reads D planes, each conv_final writes D.
void requireDisparities2d(const WeightStore& store) {
  const int want = Network::kDisparities;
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
                             "): " + c.key + " has shape " + shapeString(s) +
                             "; this BANet-2D needs D = " + std::to_string(want) + " (max_disp " +
                             std::to_string(Network::kMaxDisparity) + ")");
  }
}

// tools/convert_checkpoint.py writes max_disp and num_disp into the header metadata.
void requireDisparityMetadata(const std::map<std::string, std::string>& meta,
                              const std::string& network) {
  const std::string need = "; this " + network +
                           " needs D = " + std::to_string(Network::kDisparities) + " (max_disp " +
                           std::to_string(Network::kMaxDisparity) + ")";
  for (const auto& [key, value] : {std::pair<std::string, int>{"max_disp", Network::kMaxDisparity},
                                   {"num_disp", Network::kDisparities}}) {
    const auto it = meta.find(key);
    if (it != meta.end() && it->second != std::to_string(value))
      throw ModelFormatError("checkpoint metadata says " + key + " = " + it->second + need);
  }
}

// Which network a file holds: its metadata's `model` (tools/convert_checkpoint.py writes
// banet-2d or banet-3d), or for a file without one the keys only one network has.
std::string networkOf(const WeightStore& store, const std::map<std::string, std::string>& meta) {
  const auto it = meta.find("model");
  if (it != meta.end()) {
    if (it->second == "banet-2d" || it->second == "banet-3d") return it->second;
    throw ModelFormatError("the file's metadata names the model '" + it->second +
                           "'; BANet-CL runs banet-2d and banet-3d");
  }
  const bool is_2d =
      store.contains("cost_stem.conv.weight") || store.contains("build_cv.desc.weight");
  const bool is_3d = store.contains("corr_stem.conv.weight") || store.contains("desc.weight");
  if (is_2d && is_3d)
    throw ModelFormatError(
        "the file mixes BANet-2D keys (cost_stem.*, build_cv.*) and BANet-3D "
        "keys (corr_stem.*, desc.*); it is neither network");
  if (is_3d) return "banet-3d";
  return "banet-2d";  // also what the missing-key report then checks a foreign file against
}

void require(bool ok, const std::string& what) {
  if (!ok) throw InvalidArgument("Network: " + what);
}

void requirePlane(const OutputPlane& plane, const char* what, int width) {
  require(plane.stride >= static_cast<std::ptrdiff_t>(width * sizeof(float)),
          std::string(what) + " stride " + std::to_string(plane.stride) +
              " is less than a row of " + std::to_string(width) + " floats");
}

// Reallocates `t` unless it already has `shape`.
void ensureTensor(runtime::Runtime& rt, DeviceTensor& t, const Shape& shape,
                  const KernelConfig& config) {
  if (t && t.shape() == shape) return;
  t = DeviceTensor();  // frees the old one first
  t = DeviceTensor(rt, shape, config);
}

// A CPU device's memory is the host's: where a cgroup (v2) limits this process's memory
// below what the device reports, the limit is what there is. UINT64_MAX if none is set.
std::uint64_t cgroupMemoryLimit() {
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::uint64_t limit = 0;
  if (in >> limit) return limit;  // "max" (no limit) and a missing file fail the read
  return UINT64_MAX;
}

std::string mib(std::uint64_t bytes) {
  return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB";
}

std::uint64_t tensorBytesOf(const DeviceTensor& t, const KernelConfig& config) {
  return t ? t.paddedElements() * config.storageBytes() : 0;
}

}  // namespace

struct Network::Impl {
  bool poison_memory = false;  // NetworkOptions::poison_memory, buffers only
  struct Bound {
    const LayerSpec* spec;
    std::vector<int> inputs, outputs;
    int residual = -1;
    std::shared_ptr<LayerOp> op;
    std::vector<int> first_writes;  // outputs no earlier layer writes
  };

  // An optional output (Graph::optional_outputs): its graph tensor, a 1-channel map at 1/4
  // resolution, upsampled ×4 into `padded` (the padded input size, a narrow tensor: 4 lanes
  // a pixel) right after the layer that writes it, then cropped to the caller's size.
  struct OptionalMap {
    const Graph::OptionalOutput* spec;
    int tensor = -1;
    std::size_t writer = 0;  // the layer that writes it
    DeviceTensor padded;
    ops::CropOutput crop;
    OptionalMap(runtime::Runtime& rt, const KernelConfig& cfg) : crop(rt, narrowLayout(cfg)) {}
  };

  Impl(runtime::Runtime& runtime, const KernelConfig& cfg, Graph g, const NetworkOptions& options)
      : rt(runtime),
        config(cfg),
        graph(std::move(g)),
        left_input(runtime, layoutOf(graph.tensor(graph.left_input))),
        right_input(runtime, layoutOf(graph.tensor(graph.right_input))),
        crop(runtime, layoutOf(graph.tensor(graph.output))) {
    for (std::size_t i = 0; i < graph.tensors.size(); ++i)
      index[graph.tensors[i].name] = static_cast<int>(i);
    for (const auto& name : options.keep) tensorIndex(name);  // rejects unknown names
    poison_memory = options.poison_memory && cfg.storage != Storage::kImage;
    life = tensorLifetimes(graph, options.keep, options.keep_all_tensors);
    plan = planTensors(graph, options.keep, options.keep_all_tensors,
                       PlanRules{cfg.cb, /*across_shapes=*/cfg.storage != Storage::kImage});
    left_written = firstReader(graph, graph.left_input);
    right_written = firstReader(graph, graph.right_input);
    // Each optional output is upsampled right after its writer, so the plan may reuse its
    // memory from the next layer on.
    for (const Graph::OptionalOutput& o : graph.optional_outputs) {
      OptionalMap map(rt, config);
      map.spec = &o;
      map.tensor = tensorIndex(o.tensor);
      map.writer = writerOf(o.tensor);
      optional.push_back(std::move(map));
    }
  }

  // The layout a graph tensor is held in: the config's, or narrow (TensorSpec::narrow).
  KernelConfig layoutOf(const TensorSpec& t) const {
    return t.narrow ? narrowLayout(config) : config;
  }

  std::size_t writerOf(const std::string& tensor) const {
    for (std::size_t l = 0; l < graph.layers.size(); ++l)
      for (const auto& out : graph.layers[l].outputs)
        if (out == tensor) return l;
    throw std::logic_error("no layer writes the optional output " + tensor);
  }

  // The map of an optional output by name (Graph::OptionalOutput::name).
  OptionalMap& optionalMap(const std::string& name) {
    for (OptionalMap& m : optional)
      if (m.spec->name == name) return m;
    throw std::logic_error("the graph has no optional output " + name);
  }
  bool wanted(const OptionalMap& m, bool want_confidence, bool want_attention) const {
    return m.spec->name == "confidence" ? want_confidence : want_attention;
  }

  int tensorIndex(const std::string& name) const {
    const auto it = index.find(name);
    require(it != index.end(), "no tensor named '" + name + "'");
    return it->second;
  }

  // A narrow tensor is a layer's first input or its first output (layer_ops.h).
  NarrowTensors narrowTensorsOf(const LayerSpec& l) const {
    const auto narrow = [&](const std::string& name) { return graph.tensor(name).narrow; };
    for (std::size_t i = 0; i < l.inputs.size(); ++i)
      if (i > 0 && narrow(l.inputs[i])) throw std::logic_error(l.name + ": a narrow second input");
    for (std::size_t i = 1; i < l.outputs.size(); ++i)
      if (narrow(l.outputs[i])) throw std::logic_error(l.name + ": a narrow second output");
    if (!l.residual.empty() && narrow(l.residual))
      throw std::logic_error(l.name + ": a narrow residual");
    return {narrow(l.inputs.at(0)), narrow(l.outputs.at(0))};
  }

  void bind(const WeightStore& store) {
    // Left and right feature nets read the same keys: they share one op.
    std::map<std::string, std::shared_ptr<LayerOp>> by_weight;
    std::vector<bool> written(graph.tensors.size(), false);
    for (const LayerSpec& l : graph.layers) {
      Bound b{&l, {}, {}, -1, nullptr, {}};
      for (const auto& in : l.inputs) b.inputs.push_back(tensorIndex(in));
      for (const auto& out : l.outputs) {
        const int t = tensorIndex(out);
        b.outputs.push_back(t);
        if (!written[t]) b.first_writes.push_back(t);
        written[t] = true;
      }
      if (!l.residual.empty()) b.residual = tensorIndex(l.residual);
      std::shared_ptr<LayerOp>& shared = by_weight[l.weight];
      if (l.weight.empty() || !shared) {
        b.op = makeLayerOp(rt, l, store, config, narrowTensorsOf(l));
        if (!l.weight.empty()) shared = b.op;
      } else {
        b.op = shared;
      }
      layers.push_back(std::move(b));
    }
  }

  // The tensors at a padded size: in one arena of sub-buffers (buffer storage, where the
  // arena fits one allocation), else one allocation per slot of the plan.
  void allocate(int padded_h, int padded_w) {
    // Free the old size first; `views` stays empty (reallocated next call) if this throws.
    releaseMemory();
    const std::string size = std::to_string(padded_w) + "x" + std::to_string(padded_h);
    const std::optional<ArenaPlan> arena_plan = arenaPlanAt(padded_h, padded_w);
    requireFits(padded_h, padded_w, size, arena_plan);
    try {
      bytes = arena_plan ? allocateArena(*arena_plan, padded_h, padded_w)
                         : allocateSlots(padded_h, padded_w);
    } catch (...) {
      releaseMemory();
      try {
        throw;
      } catch (const ClError& e) {
        if (e.code() != CL_MEM_OBJECT_ALLOCATION_FAILURE && e.code() != CL_OUT_OF_RESOURCES &&
            e.code() != CL_OUT_OF_HOST_MEMORY)
          throw;
        throw OutOfMemory("Network: the device ran out of memory allocating the tensors for " +
                          size + " (" + mib(plannedBytes(padded_h, padded_w, arena_plan)) +
                          " planned): " + e.what());
      } catch (const std::bad_alloc&) {
        throw OutOfMemory("Network: host memory ran out allocating the tensors for " + size);
      }
    }
  }

  // Drops the tensors of the current size and the ops' regions of the arena.
  void releaseMemory() {
    views.clear();
    slots.clear();
    arena = runtime::Buffer();
    left_input.useStaging({});
    right_input.useStaging({});
    crop.usePlane({});
    for (OptionalMap& m : optional) m.padded = DeviceTensor();
    bytes = optional_bytes = 0;
  }

  // The arena plan at a size, or none where the tensors take a slot each: image storage, or
  // an arena past CL_DEVICE_MAX_MEM_ALLOC_SIZE (the slots may each fit).
  std::optional<ArenaPlan> arenaPlanAt(int padded_h, int padded_w) const {
    if (config.storage == Storage::kImage) return std::nullopt;
    std::vector<std::uint64_t> tensor_bytes;
    for (std::size_t i = 0; i < graph.tensors.size(); ++i)
      tensor_bytes.push_back(tensorBytesAt(static_cast<int>(i), padded_h, padded_w));
    // Sub-buffer origins at the device's alignment, and no finer than 256 bytes (whole cache
    // lines and vector loads for every tensor).
    const std::uint64_t alignment = std::max<std::uint64_t>(rt.device().base_addr_align_bytes, 256);
    ArenaPlan p = planArena(graph, life, tensor_bytes, config.cb, padded_h, padded_w, alignment);
    if (p.placement.bytes > rt.device().max_alloc_bytes) return std::nullopt;
    return p;
  }

  std::uint64_t allocateArena(const ArenaPlan& p, int padded_h, int padded_w) {
    arena = rt.allocate(p.placement.bytes);        // zero-filled
    if (poison_memory) rt.fillBytes(arena, 0xFF);  // NaN where no tensor relies on zeros
    const auto region = [&](std::size_t item) {
      return rt.subBuffer(arena, p.placement.offset[item], p.items[item].bytes);
    };
    views.reserve(graph.tensors.size());
    for (std::size_t i = 0; i < graph.tensors.size(); ++i) {
      views.emplace_back(region(i), tensorShape(static_cast<int>(i), padded_h, padded_w),
                         layoutOf(graph.tensors[i]));
      if (poison_memory && p.needs_zeroed_bytes[i]) rt.fillZero(views.back().memory());
    }
    left_input.useStaging(region(p.stagingItem(true)));
    right_input.useStaging(region(p.stagingItem(false)));
    crop.usePlane(region(p.planeItem()));
    zero_first = p.zero_first;
    return p.placement.bytes;
  }

  std::uint64_t allocateSlots(int padded_h, int padded_w) {
    std::uint64_t total = 0;
    for (int i : plan.slot_tensor) {
      slots.emplace_back(rt, tensorShape(i, padded_h, padded_w), layoutOf(graph.tensors[i]));
      total += slots.back().paddedElements() * config.storageBytes();
    }
    if (poison_memory)
      for (std::size_t s = 0; s < slots.size(); ++s)
        if (!plan.needs_zeroed_allocation[s]) rt.fillBytes(slots[s].memory(), 0xFF);  // NaN
    // Every graph tensor as a view of its slot (the slot's largest tensor has its shape).
    views.reserve(graph.tensors.size());
    for (std::size_t i = 0; i < graph.tensors.size(); ++i)
      views.push_back(slots[plan.slot_of[i]].viewAs(
          tensorShape(static_cast<int>(i), padded_h, padded_w), layoutOf(graph.tensors[i])));
    zero_first = plan.zero_first;
    return total;
  }

  Shape tensorShape(int tensor, int padded_h, int padded_w) const {
    const TensorSpec& t = graph.tensors[tensor];
    return VolumeShape{t.channels, t.depth, padded_h / t.scale, padded_w / t.scale}.planes();
  }

  // Bytes of a graph tensor at a padded size, as DeviceTensor allocates them.
  std::uint64_t tensorBytesAt(int tensor, int padded_h, int padded_w) const {
    return tensorElements(graph.tensors[tensor], config.cb, padded_h, padded_w) *
           config.storageBytes();
  }
  std::uint64_t plannedBytes(int padded_h, int padded_w,
                             const std::optional<ArenaPlan>& arena_plan) const {
    if (arena_plan) return arena_plan->placement.bytes;
    std::uint64_t total = 0;
    for (int i : plan.slot_tensor) total += tensorBytesAt(i, padded_h, padded_w);
    return total;
  }

  // Refuses, before allocating anything, a size whose tensors cannot fit the device: more
  // than 90% of its global memory in all (the rest for the weights, the driver and the
  // rest of the app), or one tensor past CL_DEVICE_MAX_MEM_ALLOC_SIZE. Allocating first
  // would take the process into the OOM killer or a driver abort instead (PoCL asserts).
  void requireFits(int padded_h, int padded_w, const std::string& size,
                   const std::optional<ArenaPlan>& arena_plan) const {
    const runtime::DeviceInfo& d = rt.device();
    const std::uint64_t planned = plannedBytes(padded_h, padded_w, arena_plan);
    std::uint64_t memory = d.global_mem_bytes;
    std::string whose = d.name;
    const std::uint64_t cgroup_limit = d.isCpu() ? cgroupMemoryLimit() : UINT64_MAX;
    if (cgroup_limit < memory) {
      memory = cgroup_limit;
      whose = "this process's cgroup (memory.max)";
    }
    const std::uint64_t budget = memory / 10 * 9;
    if (planned > budget)
      throw OutOfMemory("Network: " + size + " needs " + mib(planned) + " of tensors, more than " +
                        mib(budget) + " (90% of the " + mib(memory) + " of " + whose +
                        "); use a smaller input (e.g. downscale it)");
    if (arena_plan) return;  // one allocation, within the limit (arenaPlanAt)
    for (int i : plan.slot_tensor)
      if (tensorBytesAt(i, padded_h, padded_w) > d.max_alloc_bytes)
        throw OutOfMemory("Network: " + size + " needs a tensor (" + graph.tensors[i].name +
                          ") of " + mib(tensorBytesAt(i, padded_h, padded_w)) +
                          ", more than one allocation may hold on " + d.name + " (" +
                          mib(d.max_alloc_bytes) + ", CL_DEVICE_MAX_MEM_ALLOC_SIZE)");
  }

  // The maps and the upsampling of the requested optional outputs at the current size.
  void prepareOptional(bool want_confidence, bool want_attention) {
    if (!want_confidence && !want_attention) return;
    const Shape& in = tensor(graph.left_input).shape();
    const Shape full{1, in.h, in.w};
    if (!upsample || upsample->desc().out_h != in.h || upsample->desc().out_w != in.w)
      upsample.emplace(rt, ops::ResizeBilinearDesc{in.h, in.w, /*narrow_output=*/true}, config);
    bytes -= optional_bytes;
    optional_bytes = 0;
    for (OptionalMap& m : optional) {
      if (wanted(m, want_confidence, want_attention))
        ensureTensor(rt, m.padded, full, narrowLayout(config));
      optional_bytes += tensorBytesOf(m.padded, config);
    }
    bytes += optional_bytes;
  }

  DeviceTensor& tensor(int i) { return views[i]; }
  DeviceTensor& tensor(const std::string& name) { return tensor(tensorIndex(name)); }
  // A tensor whose values survive the pass, for intermediate(): a kept one or the output
  // (the last written).
  DeviceTensor& kept(const std::string& name) {
    const int i = tensorIndex(name);
    require(plan.kept[i] || name == graph.output,
            "tensor '" + name +
                "' shares memory with later tensors; name it in "
                "NetworkOptions::keep to read it after compute()");
    require(!views.empty(), "no intermediates before the first compute()");
    return tensor(i);
  }

  // Enqueues the layers; `write_input(tensor)` enqueues a graph input's conversion, called
  // just before the input's first reader (tensorLifetimes: its memory is free until then).
  template <typename WriteInput>
  void run(bool want_confidence, bool want_attention, WriteInput write_input) {
    std::vector<const DeviceTensor*> in;
    std::vector<DeviceTensor*> out;
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const Bound& b = layers[l];
      if (static_cast<int>(l) == left_written) write_input(tensorIndex(graph.left_input));
      if (static_cast<int>(l) == right_written) write_input(tensorIndex(graph.right_input));
      in.clear();
      out.clear();
      for (int i : b.inputs) in.push_back(&tensor(i));
      for (int i : b.outputs) out.push_back(&tensor(i));
      // An output written on request is null unless asked for (the regression's kernel then
      // writes d0 alone, bit-identical either way).
      for (const OptionalMap& m : optional)
        if (m.writer == l && m.spec->on_request && !wanted(m, want_confidence, want_attention))
          for (std::size_t o = 0; o < b.outputs.size(); ++o)
            if (b.outputs[o] == m.tensor) out[o] = nullptr;
      for (int i : b.first_writes)
        if (zero_first[i]) rt.fillZero(tensor(i).memory(), tensor(i).bytes());
      b.op->enqueue(in, out, b.residual >= 0 ? &tensor(b.residual) : nullptr, b.spec->out_offset,
                    b.spec->name);
      for (OptionalMap& m : optional)
        if (m.writer == l && wanted(m, want_confidence, want_attention))
          upsampleInto(tensor(m.tensor), m.padded, m.spec->name + "_upsample");
    }
  }

  // The tensors for a width × height pair and the optional maps. A new size reallocates
  // without waiting: passes still in flight keep the old buffers, which OpenCL frees only
  // when the commands using them are done, and an in-order queue runs the new pass after
  // them. Nothing here may wait for the queue: an application's wait list can hold it.
  void prepare(int width, int height, bool want_confidence, bool want_attention) {
    const ops::ImagePadding pad = ops::imagePadding(width, height);
    const int ph = pad.paddedHeight(height), pw = pad.paddedWidth(width);
    if (views.empty() || tensor(graph.left_input).shape().h != ph ||
        tensor(graph.left_input).shape().w != pw)
      allocate(ph, pw);
    prepareOptional(want_confidence, want_attention);
  }

  // Runs `enqueue_pass`; if it throws, `forget` drops what the caller keeps of the pass and
  // the queue is finished, so nothing of it still runs (writing outputs) after the throw.
  template <typename Pass, typename Forget>
  void guarded(Pass enqueue_pass, Forget forget) {
    try {
      enqueue_pass();
    } catch (...) {
      forget();
      try {
        rt.finish();
      } catch (const Error&) {  // the queue is broken too; the first error is the one to report
      }
      throw;
    }
  }

  void upsampleInto(const DeviceTensor& quarter, DeviceTensor& padded, const std::string& label) {
    upsample->enqueue(quarter, padded, {}, label);
  }

  runtime::Runtime& rt;
  // compute()'s frame: its pixel copies keep their capacity from pass to pass.
  NetworkFrame sync_frame;
  KernelConfig config;
  Graph graph;
  std::map<std::string, int> index;
  std::vector<Bound> layers;
  std::vector<Lifetime> life;  // per graph tensor (tensorLifetimes)
  // The layers before which the inputs are written: their first readers (not life[].first,
  // which for a kept input is before the pass).
  int left_written = 0, right_written = 0;
  TensorPlan plan;
  runtime::Buffer arena;                    // buffer storage: every tensor a region of it
  std::vector<DeviceTensor> slots;          // else per plan slot, allocated for the size
  std::vector<DeviceTensor> views;          // per graph tensor, in the arena or its slot
  std::vector<bool> zero_first;             // per graph tensor, at the current size
  std::uint64_t bytes = 0;                  // of the arena or slots, and the optional maps
  std::uint64_t optional_bytes = 0;         // of the optional outputs' tensors
  std::uint64_t weight_values = 0;          // numbers in the model file
  ops::ImageInput left_input, right_input;  // one staging buffer each
  ops::CropOutput crop;

  // Optional outputs (Graph::optional_outputs), their maps allocated when first asked for
  // at a size.
  std::vector<OptionalMap> optional;
  std::optional<ops::ResizeBilinear> upsample;  // 1/4 resolution → padded size
};

Network::Network(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Network::Network(Network&&) noexcept = default;
Network& Network::operator=(Network&&) noexcept = default;
Network::~Network() = default;

int preferredChannelBlock(const SafeTensors& weights) {
  return networkOf(WeightStore(weights), weights.metadata()) == "banet-3d" ? 8 : 0;
}

Network Network::load(runtime::Runtime& rt, const std::string& path, const KernelConfig& config,
                      const NetworkOptions& options) {
  return load(rt, SafeTensors::fromFile(path), config, options);
}

Network Network::load(runtime::Runtime& rt, const SafeTensors& weights, const KernelConfig& config,
                      const NetworkOptions& options) {
  const WeightStore store(weights);
  const std::string network = networkOf(store, weights.metadata());
  const bool is_3d = network == "banet-3d";
  if (!is_3d) requireDisparities2d(store);
  requireDisparityMetadata(weights.metadata(), is_3d ? "BANet-3D" : "BANet-2D");
  // The key set is checked before anything touches the device.
  Graph graph = is_3d ? buildBanet3dGraph(kDisparities) : buildBanet2dGraph(kDisparities);
  store.requireExactly(expectedWeights(graph),
                       (is_3d ? "BANet-3D" : "BANet-2D") + std::string(" (the file's ") +
                           (weights.metadata().count("model") ? "metadata says " : "keys say ") +
                           network + ")");
  if (!options.keep_all_tensors) {
    fuseExpansions(graph, options.expand_fusion, options.keep);
    if (options.fuse_projections) {
      const KernelConfig resolved = rt.resolve(config);
      fuseProjections(graph, options.keep, [&](const LayerSpec& d, const LayerSpec& p) {
        return ops::depthwiseProjectPays(rt, resolved, d.cout, p.cout);
      });
    }
    fuseUpsamplingHead(graph, options.keep);
  }
  auto impl = std::make_unique<Impl>(rt, config, std::move(graph), options);
  impl->bind(store);
  for (const TensorEntry& t : weights.tensors())
    impl->weight_values += static_cast<std::uint64_t>(t.elements());
  return Network(std::move(impl));
}

void Network::compute(const ops::HostImage& left, const ops::HostImage& right, float* disparity,
                      std::ptrdiff_t stride_bytes) {
  NetworkOutputs outputs;
  outputs.disparity = {disparity, stride_bytes};
  compute(left, right, outputs);
}

void Network::compute(const ops::HostImage& left, const ops::HostImage& right,
                      const NetworkOutputs& outputs) {
  submit(left, right, outputs, impl_->sync_frame);
  wait(impl_->sync_frame);
}

void Network::submit(const ops::HostImage& left, const ops::HostImage& right,
                     const NetworkOutputs& outputs, NetworkFrame& frame) {
  require(!frame.inFlight(), "the frame is still in flight: wait for it first");
  require(left.width > 0 && left.height > 0, "image size " + std::to_string(left.width) + "x" +
                                                 std::to_string(left.height) + " is not positive");
  require(left.width == right.width && left.height == right.height,
          "left image is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
              ", right image is " + std::to_string(right.width) + "x" +
              std::to_string(right.height) + "; they must match");
  require(outputs.disparity.data != nullptr, "disparity output is null");
  requirePlane(outputs.disparity, "disparity", left.width);
  const bool want_confidence = outputs.confidence.data != nullptr;
  const bool want_attention = outputs.attention.data != nullptr;
  if (want_confidence) requirePlane(outputs.confidence, "confidence", left.width);
  if (want_attention) requirePlane(outputs.attention, "attention", left.width);

  Impl& m = *impl_;
  m.guarded(
      [&] {
        m.prepare(left.width, left.height, want_confidence, want_attention);
        m.run(want_confidence, want_attention, [&](int input) {
          if (m.graph.tensors[input].name == m.graph.left_input)
            m.left_input.enqueue(left, frame.left_pixels, m.tensor(input), "left_input");
          else
            m.right_input.enqueue(right, frame.right_pixels, m.tensor(input), "right_input");
        });
        m.crop.enqueue(m.tensor(m.graph.output), left.width, left.height, 0, "crop_output");
        for (Impl::OptionalMap& o : m.optional)
          if (m.wanted(o, want_confidence, want_attention))
            o.crop.enqueue(o.padded, left.width, left.height, 0, o.spec->name + "_crop");
        frame.reads.push_back(m.crop.readAsync(outputs.disparity.data, outputs.disparity.stride));
        if (want_confidence)
          frame.reads.push_back(
              m.optionalMap("confidence")
                  .crop.readAsync(outputs.confidence.data, outputs.confidence.stride));
        if (want_attention)
          frame.reads.push_back(
              m.optionalMap("attention")
                  .crop.readAsync(outputs.attention.data, outputs.attention.stride));
        m.rt.flush();
      },
      [&] { frame.reads.clear(); });
}

void Network::prepare(int width, int height, bool confidence, bool attention) {
  impl_->guarded([&] { impl_->prepare(width, height, confidence, attention); }, [] {});
}

void Network::enqueue(const ops::DeviceImage& left, const ops::DeviceImage& right,
                      const DeviceOutputs& outputs) {
  require(left.width == right.width && left.height == right.height,
          "left image is " + std::to_string(left.width) + "x" + std::to_string(left.height) +
              ", right image is " + std::to_string(right.width) + "x" +
              std::to_string(right.height) + "; they must match");
  require(outputs.disparity.memory != nullptr, "disparity output is null");
  const bool want_confidence = outputs.confidence.memory != nullptr;
  const bool want_attention = outputs.attention.memory != nullptr;
  Impl& m = *impl_;
  const int w = left.width, h = left.height;
  m.guarded(
      [&] {
        m.prepare(w, h, want_confidence, want_attention);
        m.run(want_confidence, want_attention, [&](int input) {
          if (m.graph.tensors[input].name == m.graph.left_input)
            m.left_input.enqueue(left, m.tensor(input), "left_input");
          else
            m.right_input.enqueue(right, m.tensor(input), "right_input");
        });
        m.crop.enqueueInto(m.tensor(m.graph.output), w, h, 0, outputs.disparity, "crop_output");
        if (want_confidence) {
          Impl::OptionalMap& o = m.optionalMap("confidence");
          o.crop.enqueueInto(o.padded, w, h, 0, outputs.confidence, "confidence_crop");
        }
        if (want_attention) {
          Impl::OptionalMap& o = m.optionalMap("attention");
          o.crop.enqueueInto(o.padded, w, h, 0, outputs.attention, "attention_crop");
        }
      },
      [] {});
}

void Network::wait(NetworkFrame& frame) {
  require(frame.inFlight(), "the frame is not in flight");
  // Emptied however the wait ends: a failed frame is over, the next one is not poisoned.
  std::vector<EventHandle> reads = std::move(frame.reads);
  frame.reads.clear();
  try {
    for (const EventHandle& read : reads) impl_->rt.wait(read, "the frame's read-back");
  } catch (...) {
    // Nothing of the frame may still be reading its pixels or writing the caller's outputs.
    try {
      impl_->rt.finish();
    } catch (const Error&) {  // the queue is broken too; the first error is the one to report
    }
    throw;
  }
  frame.left_pixels.clear();
  frame.right_pixels.clear();
}

const Graph& Network::graph() const {
  return impl_->graph;
}

const KernelConfig& Network::config() const {
  return impl_->config;
}

std::vector<float> Network::intermediate(const std::string& name) const {
  return download(impl_->rt, impl_->kept(name));
}

Shape Network::intermediateShape(const std::string& name) const {
  return impl_->kept(name).shape();
}

std::uint64_t Network::weightValues() const {
  return impl_->weight_values;
}

std::uint64_t Network::tensorBytes() const {
  return impl_->bytes;
}

std::uint64_t Network::unsharedTensorBytes() const {
  if (impl_->views.empty()) return 0;
  const Shape& in = impl_->views[impl_->tensorIndex(impl_->graph.left_input)].shape();
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < impl_->graph.tensors.size(); ++i)
    total += impl_->tensorBytesAt(static_cast<int>(i), in.h, in.w);
  return total;
}

}  // namespace banet::model
