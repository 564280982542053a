// Placement of a pass's tensors in one device allocation (an arena): each item gets a byte
// offset, and two items live at the same time never share a byte, while items whose
// lifetimes are disjoint may. Unlike the slots of tensor_plan.h (whose tensors share the
// first bytes of an allocation sized for the largest), an item may sit in the free bytes
// between others, so the arena comes close to the most bytes ever live at once.
#pragma once

#include <cstdint>
#include <vector>

namespace banet::model {

// The layers during which an item is live, both inclusive (tensor_plan.h tensorLifetimes).
struct Lifetime {
  int first = 0, last = 0;
  bool overlaps(const Lifetime& other) const { return first <= other.last && other.first <= last; }
};

struct ArenaItem {
  std::uint64_t bytes = 0;
  Lifetime life;
};

struct ArenaPlacement {
  std::vector<std::uint64_t> offset;  // per item, a multiple of the alignment
  std::uint64_t bytes = 0;            // the arena: the end of the last item, aligned
};

// Greedy placements (as TFLite's arena planner): items in an order, each at the lowest
// offset of the smallest gap between the items already placed that overlap it in time where
// it fits, else above them. Tries the orders largest bytes × lifetime first and largest
// bytes first, and keeps the smaller arena; deterministic. `alignment` > 0 (the device's
// CL_DEVICE_MEM_BASE_ADDR_ALIGN for sub-buffers); items of 0 bytes get offset 0.
ArenaPlacement placeInArena(const std::vector<ArenaItem>& items, std::uint64_t alignment);

// The most bytes live at one layer: no placement can need less (tests, reports).
std::uint64_t peakLiveBytes(const std::vector<ArenaItem>& items);

// Whether the byte ranges of items a and b intersect.
bool bytesOverlap(const std::vector<ArenaItem>& items, const ArenaPlacement& placement, int a,
                  int b);

}  // namespace banet::model
