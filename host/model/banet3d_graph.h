// BANet-3D as a Graph (host/model/graph.h): its layer list, as docs/banet3d.md specifies it
// (tools/banet3d_ref.py is the reference it follows).
#pragma once

#include "host/model/graph.h"

namespace banet::model {

// The complete BANet-3D inference graph for `num_disp` disparity planes at 1/4 resolution
// (48 for the authors' max_disp 192; a multiple of 8, halved three times in the
// hourglasses). Tensors the golden tests compare carry the fixture names: left_padded,
// right_padded, f4_left, f4_right, f8_left, f16_left, f32_left, s2_left, corr (1 × D
// volume), cv (8 × D), attn, agg0, agg1 (1 × D), d0, up_logits, disp_padded.
Graph buildBanet3dGraph(int num_disp);

}  // namespace banet::model
