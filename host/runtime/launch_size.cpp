#include "host/runtime/launch_size.h"

#include <algorithm>

#include "host/runtime/runtime.h"

namespace banet::runtime {
namespace {

std::size_t floorPow2(std::size_t v) {
  std::size_t p = 1;
  while (p * 2 <= v) p *= 2;
  return p;
}

std::size_t ceilPow2(std::size_t v) {
  std::size_t p = 1;
  while (p < v) p *= 2;
  return p;
}

bool contains(const std::string& s, const char* word) {
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find(word) != std::string::npos;
}

}  // namespace

std::size_t gpuGroupTarget(const DeviceInfo& device) {
  // Vendor rows first, then the class default. Adreno: 128 (its waves are 64 or 128
  // fibers; Qualcomm's guide recommends multiples of the wave); NVIDIA: 128 (4 warps);
  // AMD: 256 (4 waves of 64); Intel: 128 (SIMD16 x 8); Mesa's llvmpipe (rusticl): 64 (SIMD
  // lanes of 8, and a group runs on one thread).
  const std::string who = device.vendor + " " + device.name + " " + device.platform_name;
  if (contains(who, "qualcomm") || contains(who, "adreno")) return 128;
  if (contains(who, "nvidia")) return 128;
  if (contains(who, "advanced micro") || contains(who, "amd")) return 256;
  if (contains(who, "intel")) return 128;
  if (contains(who, "llvmpipe")) return 64;
  return 64;
}

Range chooseLocalSize(const DeviceInfo& device, const Kernel& kernel, const Range& global,
                      const Range& cpu_local) {
  const std::size_t limit = std::max<std::size_t>(1, kernel.limits().max_work_group);
  Range local = cpu_local;
  // A kernel that declares its work-group size (a local tile sized at build time) runs only
  // with that size, on every device.
  if (kernel.limits().required_local[0] != 0) {
    for (std::size_t i = 0; i < local.dims; ++i) local.size[i] = kernel.limits().required_local[i];
    return local;
  }
  if (kernel.config().tiles != TileClass::kGpu) {
    // Keep the op's shape; halve the largest dimension until the kernel's limit holds.
    for (;;) {
      std::size_t total = 1;
      for (std::size_t i = 0; i < local.dims; ++i) total *= local.size[i];
      if (total <= limit) break;
      std::size_t* widest = std::max_element(local.size, local.size + local.dims);
      *widest = std::max<std::size_t>(1, *widest / 2);
    }
    return local;
  }
  // At least the preferred multiple, so a full group is whole waves/warps.
  const std::size_t multiple = std::max<std::size_t>(1, kernel.limits().preferred_multiple);
  std::size_t budget = floorPow2(std::min(std::max(gpuGroupTarget(device), multiple), limit));
  local = global;
  for (std::size_t i = 0; i < global.dims; ++i) {
    const std::size_t want = std::min(ceilPow2(std::max<std::size_t>(1, global.size[i])), budget);
    local.size[i] = want;
    budget = std::max<std::size_t>(1, budget / want);
  }
  // A group that covers the whole launch with fewer work-items than the preferred multiple
  // is fine (a small launch); otherwise dimension 0 was filled first, so the product is a
  // power of two of at least the multiple when the target is.
  return local;
}

}  // namespace banet::runtime
