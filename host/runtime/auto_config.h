#pragma once
// The kernel configuration `auto` picks for a device, from its capabilities alone.
#include "host/runtime/device.h"
#include "host/runtime/kernel_config.h"

namespace banet::runtime {

// Two questions, each answered by what the device reports:
// - Are work-items SIMD lanes? (a GPU, dedicated local memory, or a native float vector
//   width of 1, as rusticl's llvmpipe reports): then CB 4 and, where the device has images,
//   image storage for tensors and weights. Otherwise (PoCL vectorises inside a work-item,
//   width 8) CB 16 buffers, measured fastest there (docs/layout.md).
// - Does the device need many work-items? (a GPU or dedicated local memory): then
//   GPU-class tiles and launch sizes; otherwise CPU-class register tiles, enough
//   work-items for a few CPU threads (on rusticl both classes measured alike at 224x96:
//   docs/performance.md).
// fma where CL_DEVICE_SINGLE_FP_CONFIG says FMA is native, else mad; fp32.
KernelConfig autoConfig(const DeviceInfo& device);

}  // namespace banet::runtime
