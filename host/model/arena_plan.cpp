#include "host/model/arena_plan.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace banet::model {
namespace {

std::uint64_t alignUp(std::uint64_t value, std::uint64_t alignment) {
  return (value + alignment - 1) / alignment * alignment;
}

ArenaPlacement placeInOrder(const std::vector<ArenaItem>& items, const std::vector<int>& order,
                            std::uint64_t alignment) {
  ArenaPlacement p;
  p.offset.assign(items.size(), 0);
  std::vector<int> placed;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> busy;  // [begin, end) of live mates
  for (int item : order) {
    const std::uint64_t size = items[item].bytes;
    if (size == 0) continue;
    busy.clear();
    for (int other : placed)
      if (items[other].life.overlaps(items[item].life))
        busy.emplace_back(p.offset[other], p.offset[other] + items[other].bytes);
    std::sort(busy.begin(), busy.end());
    std::uint64_t cursor = 0, best = UINT64_MAX, best_gap = UINT64_MAX;
    for (const auto& [begin, end] : busy) {
      if (begin > cursor && begin - cursor >= size && begin - cursor < best_gap) {
        best = cursor;
        best_gap = begin - cursor;
      }
      cursor = std::max(cursor, alignUp(end, alignment));
    }
    p.offset[item] = best != UINT64_MAX ? best : cursor;
    p.bytes = std::max(p.bytes, alignUp(p.offset[item] + size, alignment));
    placed.push_back(item);
  }
  return p;
}

}  // namespace

ArenaPlacement placeInArena(const std::vector<ArenaItem>& items, std::uint64_t alignment) {
  if (alignment == 0) throw std::invalid_argument("placeInArena: alignment 0");
  for (const ArenaItem& item : items)
    if (item.life.first > item.life.last)
      throw std::invalid_argument("placeInArena: an item's lifetime ends before it begins");
  std::vector<int> by_area(items.size());
  std::iota(by_area.begin(), by_area.end(), 0);
  std::vector<int> by_size = by_area;
  const auto area = [&](int i) {
    const double layers = static_cast<double>(items[i].life.last) - items[i].life.first + 1;
    return static_cast<double>(items[i].bytes) * layers;
  };
  std::stable_sort(by_area.begin(), by_area.end(), [&](int a, int b) { return area(a) > area(b); });
  std::stable_sort(by_size.begin(), by_size.end(),
                   [&](int a, int b) { return items[a].bytes > items[b].bytes; });
  ArenaPlacement best = placeInOrder(items, by_area, alignment);
  ArenaPlacement other = placeInOrder(items, by_size, alignment);
  return other.bytes < best.bytes ? other : best;
}

std::uint64_t peakLiveBytes(const std::vector<ArenaItem>& items) {
  // Sweep over the lifetimes' ends: +bytes at first, −bytes after last.
  std::map<long long, long long> delta;
  for (const ArenaItem& item : items) {
    delta[item.life.first] += static_cast<long long>(item.bytes);
    delta[static_cast<long long>(item.life.last) + 1] -= static_cast<long long>(item.bytes);
  }
  long long live = 0, peak = 0;
  for (const auto& [layer, change] : delta) {
    live += change;
    peak = std::max(peak, live);
  }
  return static_cast<std::uint64_t>(peak);
}

bool bytesOverlap(const std::vector<ArenaItem>& items, const ArenaPlacement& placement, int a,
                  int b) {
  if (items[a].bytes == 0 || items[b].bytes == 0) return false;
  return placement.offset[a] < placement.offset[b] + items[b].bytes &&
         placement.offset[b] < placement.offset[a] + items[a].bytes;
}

}  // namespace banet::model
