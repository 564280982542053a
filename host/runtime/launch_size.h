// Work-group sizes from the device and the kernel, not fixed: a small table of defaults per
// device class (and GPU vendor, as CLBlast's database falls back from device to vendor to
// class), always within CL_KERNEL_WORK_GROUP_SIZE and, on GPUs, a multiple of
// CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE where the launch is large enough.
#pragma once

#include <cstddef>

#include "host/runtime/device.h"
#include "host/runtime/kernel.h"

namespace banet::runtime {

struct Range;

// Work-items per group a GPU-class launch aims at on this device (the table).
std::size_t gpuGroupTarget(const DeviceInfo& device);

// The local size of one launch of `kernel` over `global`. CPU-class kernels take the op's
// `cpu_local` (fixed per kernel, because PoCL compiles a kernel again for every new local
// size), shrunk to the kernel's limit; GPU-class kernels get a group of about
// gpuGroupTarget() work-items, widest along dimension 0 (neighbouring pixels), fitted to the
// launch so small launches do not idle most of a group. A kernel with a
// reqd_work_group_size gets exactly that.
Range chooseLocalSize(const DeviceInfo& device, const Kernel& kernel, const Range& global,
                      const Range& cpu_local);

}  // namespace banet::runtime
