// BANet-2D as a Graph (host/model/graph.h): its layer list, built from the architecture
// (docs/model.md; tools/banet_ref.py is the reference it follows).
#pragma once

#include "host/model/graph.h"

namespace banet::model {

// The complete BANet-2D inference graph for `num_disp` disparity planes (48 for the
// authors' max_disp 192). Tensors the golden tests compare carry the fixture names:
// left_padded, right_padded, f4_left, f4_right, f8_left, f16_left, s2_left, corr, cv,
// attn, agg0, agg1, d0, up_logits (softmax of it = up_weights), disp_padded.
Graph buildBanet2dGraph(int num_disp);

}  // namespace banet::model
