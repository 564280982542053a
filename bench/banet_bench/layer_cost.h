// Work of one layer at a padded input size, from the layer list alone: multiply-accumulates
// and an estimate of the bytes it moves; and the paper's stage of a launch label. Kept in
// bench/ (the model has its own stage function for the C API; this one stays independent).
#pragma once

#include <string>

#include "host/model/banet2d_graph.h"
#include "host/runtime/kernel_config.h"

namespace banet::bench {

struct LayerCost {
  double macs = 0;
  double bytes = 0;
};

// Dense and pointwise convs: cin·cout·k²·H_out·W_out; depthwise: c·9·H_out·W_out; transposed
// convs at input resolution (cin·cout·k²·H_in·W_in); the correlation 32 per output element,
// as tools/banet_ref.py --macs counts. Bytes: each input and residual tensor read once
// (channels padded to the block), the layer's output channels written once, the weights
// read once, in the config's storage precision: a lower bound on the traffic.
LayerCost layerCost(const model::Graph& graph, const model::LayerSpec& layer, int padded_width,
                    int padded_height, const KernelConfig& config);

// The six stages in pass order.
constexpr int kStages = 6;
const char* stageName(int stage);
// fnet.* / stem_* → features, build_cv.* / cost_stem → correlation, spa_att.* / split →
// attention, cost_agg0.* → detail aggregation, cost_agg1.* → smooth aggregation, anything
// else (regression, spx*, upsampling, image input, crop) → regression + upsampling.
int stageOf(const std::string& label);

}  // namespace banet::bench
