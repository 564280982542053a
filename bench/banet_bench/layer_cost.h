// Work of one layer at a padded input size, from the layer list alone: multiply-accumulates
// and an estimate of the bytes it moves; and the report's names of the stages (which layer
// is in which stage the network's graph says: model::Graph::stageOf).
#pragma once

#include <string>

#include "host/model/graph.h"
#include "host/runtime/kernel_config.h"

namespace banet::bench {

struct LayerCost {
  double macs = 0;
  double bytes = 0;
};

// Dense and pointwise convs: cin·cout·k²·H_out·W_out (3-D: k³ and D_out); depthwise:
// c·9·H_out·W_out; transposed convs at input resolution (cin·cout·k²·H_in·W_in, 3-D k³·D_in);
// the correlation C per output element,
// as tools/banet_ref.py --macs counts. Bytes: each input and residual tensor read once
// (channels padded to the block), the layer's output channels written once, the weights
// read once, in the config's storage precision: a lower bound on the traffic.
LayerCost layerCost(const model::Graph& graph, const model::LayerSpec& layer, int padded_width,
                    int padded_height, const KernelConfig& config);

// The six stages in pass order (model::Stage).
constexpr int kStages = model::kStageCount;
const char* stageName(int stage);

}  // namespace banet::bench
