// The op behind each LayerSpec: weights read from the checkpoint (shape-checked, BatchNorm
// folded), the host op constructed once, and a uniform enqueue over the layer's tensors.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host/model/graph.h"
#include "host/model/weight_store.h"
#include "host/runtime/runtime.h"
#include "host/tensor/tensor.h"

namespace banet::model {

class LayerOp {
 public:
  virtual ~LayerOp() = default;
  // Enqueues the layer (never waits). `inputs`/`outputs` follow the LayerSpec's order; an
  // output written on request (Graph::OptionalOutput::on_request) is null when not asked
  // for; `residual` is null when the layer has none.
  virtual void enqueue(const std::vector<const DeviceTensor*>& inputs,
                       const std::vector<DeviceTensor*>& outputs, const DeviceTensor* residual,
                       int out_offset, const std::string& label) = 0;
};

// Adds the checkpoint keys `layer` reads and the shape each must have: the weight in
// PyTorch layout (transposed conv [cin][cout][k][k], 3-D ones a third k), its own bias, and
// the four BatchNorm vectors of the folded BN.
void expectedWeights(const LayerSpec& layer, std::map<std::string, TensorShape>& shapes);
// Every key the graph's layers read (fused or not: the same checkpoint loads either).
std::map<std::string, TensorShape> expectedWeights(const Graph& graph);

// Which of a layer's tensors are narrow (TensorSpec::narrow): its first input, its output.
// A conv reads a narrow input (the images), the context upsampling (fused or not) writes a
// narrow output (the disparity); makeLayerOp refuses them for other kinds (std::logic_error).
struct NarrowTensors {
  bool input = false;
  bool output = false;
};

// The layer's op with its weights from `store`; throws ModelFormatError for a weight that
// is mis-shaped or not finite.
std::unique_ptr<LayerOp> makeLayerOp(runtime::Runtime& rt, const LayerSpec& layer,
                                     const WeightStore& store, const KernelConfig& config,
                                     NarrowTensors narrow = {});

}  // namespace banet::model
