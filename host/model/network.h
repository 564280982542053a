// BANet-2D or BANet-3D inference on one OpenCL device: one executor for both networks.
// Loads an authors' checkpoint (converted to safetensors by tools/convert_checkpoint.py,
// which names the network in the file's metadata), builds that network's Graph
// (host/model/banet2d_graph.h, banet3d_graph.h), runs its layer list, pads and crops as the
// authors' evaluation. The C API wraps this class.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "host/model/graph.h"
#include "host/model/graph_fusion.h"
#include "host/model/safetensors.h"
#include "host/ops/crop_output.h"
#include "host/ops/image_input.h"
#include "host/runtime/runtime.h"
#include "host/tensor/tensor.h"

namespace banet::model {

struct NetworkOptions {
  // Tensors whose lifetimes do not overlap share device memory (tensor_plan.h), so most
  // intermediates, the inputs (left_padded, right_padded) too, are overwritten during a
  // pass. These stay readable through intermediate() after compute(): the tensors named
  // in `keep`, or every tensor with `keep_all_tensors` (tests, debugging), and the output
  // (disp_padded), the last written.
  std::set<std::string> keep;
  bool keep_all_tensors = false;
  // Inverted-residual expansions run fused into their depthwise conv (graph_fusion.h), the
  // expanded tensors never stored; none with keep_all_tensors, which keeps every tensor.
  // The upsampling head (spx.0 and the context upsampling) always runs fused, its 9 logits
  // never stored, unless they are kept (up_logits in `keep`, or keep_all_tensors).
  ExpandFusion expand_fusion = ExpandFusion::kAuto;
  // Depthwise convs run fused into the 1×1 projection that reads them where
  // ops::depthwiseProjectPays says so (graph_fusion.h, fuseProjections), their outputs never
  // stored; not with keep_all_tensors.
  bool fuse_projections = true;
  // Tests: fill the tensor memory with NaN bytes when it is allocated (buffer storage),
  // except where the plan relies on zeros (TensorPlan::needs_zeroed_allocation), so a
  // kernel that reads what no layer wrote, or padding lanes the plan failed to zero,
  // turns the disparity into NaN instead of passing unseen.
  bool poison_memory = false;
};

// A caller's float plane of the input's size: rows `stride` bytes apart (stride >= width · 4;
// the bytes between rows are not touched). Null data: not wanted.
struct OutputPlane {
  float* data = nullptr;
  std::ptrdiff_t stride = 0;
};

struct NetworkOutputs {
  OutputPlane disparity;  // required: disparity of the left image in pixels
  // Optional, computed only when asked for, each at 1/4 resolution, upsampled bilinearly ×4
  // to the padded size and cropped like the disparity: the probability mass within one
  // level of the estimate (Σ P[d] over |d − d0| ≤ 1), and the attention map A.
  OutputPlane confidence;
  OutputPlane attention;
};

// A pass in flight (Network::submit .. wait): the packed pixels its uploads read and the
// events of its read-backs. Owned by the caller; movable, so frames can queue up.
struct NetworkFrame {
  std::vector<unsigned char> left_pixels, right_pixels;
  std::vector<EventHandle> reads;
  bool inFlight() const { return !reads.empty(); }
};

// The channel block a file's network prefers on buffer storage, a cap on the device's
// automatic choice (Runtime::defaultConfig): BANet-3D's volumes have 8 channels, which a
// block of 16 pads to twice their size (960×544 fp32: 356 MB of tensors instead of 206).
// 0: none (BANet-2D). Throws ModelFormatError as load() for a file of neither network.
int preferredChannelBlock(const SafeTensors& weights);

class Network {
 public:
  static constexpr int kMaxDisparity = 192;               // the authors' max_disp (both)
  static constexpr int kDisparities = kMaxDisparity / 4;  // D planes at 1/4 resolution

  // Reads the weights, takes the network from the file's metadata (`model`: banet-2d or
  // banet-3d; without it, from the keys only one network has), checks every key and shape
  // (ModelFormatError lists what is wrong), folds the BatchNorms and uploads the weights in
  // `config`'s storage precision. The
  // Runtime must outlive the model. ModelFileError when the file cannot be read.
  static Network load(runtime::Runtime& rt, const std::string& path, const KernelConfig& config,
                      const NetworkOptions& options = {});
  static Network load(runtime::Runtime& rt, const SafeTensors& weights, const KernelConfig& config,
                      const NetworkOptions& options = {});

  Network(Network&&) noexcept;
  Network& operator=(Network&&) noexcept;
  ~Network();

  // Disparity of `left` in pixels: left.height rows of left.width floats written
  // `stride_bytes` apart. Both images must have one size (any size; padded by edge
  // replication to a multiple of 32, centred, and cropped back). The device tensors are
  // allocated on the first call and again only when the size changes; the whole pass is
  // enqueued and waited for once. Throws InvalidArgument for bad arguments.
  void compute(const ops::HostImage& left, const ops::HostImage& right, float* disparity,
               std::ptrdiff_t stride_bytes);
  // The same with the optional outputs; the disparity is bit-identical with or without them.
  // It is submit() and wait() in one.
  void compute(const ops::HostImage& left, const ops::HostImage& right,
               const NetworkOutputs& outputs);
  // Enqueues compute()'s whole pass, flushes it to the device and returns without waiting:
  // the pixels are copied into `frame` (the caller may reuse its images), the outputs'
  // memory is written when wait(frame) returns and must stay valid until then. Frames run in
  // submission order on the runtime's in-order queue. If it throws, nothing of the pass is
  // left running (it waits for what it had enqueued), so no output is written afterwards.
  void submit(const ops::HostImage& left, const ops::HostImage& right,
              const NetworkOutputs& outputs, NetworkFrame& frame);
  // Waits for a submitted frame's read-backs and empties `frame`; throws ClError when a
  // command of its pass failed on the device.
  void wait(NetworkFrame& frame);

  // The whole pass from an application's device images into its device planes (the
  // disparity required, the optional ones when their memory is set): no host copy, no
  // wait. The caller orders it against its own work (Runtime::waitFor / marker). If it
  // throws, nothing of the pass is left running.
  struct DeviceOutputs {
    ops::DevicePlane disparity, confidence, attention;
  };
  // Allocates what a width × height pass needs (and the optional outputs' maps), which
  // may block on the queue (zero fills): before an application's wait list is enqueued.
  // The passes above call it themselves.
  void prepare(int width, int height, bool confidence, bool attention);
  void enqueue(const ops::DeviceImage& left, const ops::DeviceImage& right,
               const DeviceOutputs& outputs);

  const Graph& graph() const;
  const KernelConfig& config() const;
  // A kept tensor (see NetworkOptions) of the last compute() in NCHW order (names:
  // graph().tensors, e.g. "f4_left", "corr", "d0", "disp_padded"); waits for the device.
  // Throws InvalidArgument for an unknown or unkept name, or before the first compute().
  std::vector<float> intermediate(const std::string& name) const;
  Shape intermediateShape(const std::string& name) const;
  // Device bytes of the tensor memory at the current input size (0 before the first
  // compute()).
  std::uint64_t tensorBytes() const;
  // Numbers in the model file the network was loaded from (its tensors' elements).
  std::uint64_t weightValues() const;
  // What one buffer per graph tensor would take at the current input size (what the memory
  // plan saves: host/model/tensor_plan.h); 0 before the first compute().
  std::uint64_t unsharedTensorBytes() const;

 private:
  struct Impl;
  explicit Network(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace banet::model
