// Activations fused into op epilogues; values match ACT_* in cl_kernels/common.clh.
#pragma once

namespace banet::ops {

// kLeakyRelu: slope 0.01 below zero (PyTorch's default, BANet-3D's every BasicConv).
enum class Activation : int { kNone = 0, kRelu = 1, kRelu6 = 2, kSigmoid = 3, kLeakyRelu = 4 };

const char* activationName(Activation act);

}  // namespace banet::ops
