// placeInArena (host/model/arena_plan.h) against checks of the test's own: items live at the
// same time never share a byte, offsets are aligned, and the arena is no smaller than the
// most bytes live at once.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "host/model/arena_plan.h"

namespace banet::model {
namespace {

void expectValidPlacement(const std::vector<ArenaItem>& items, const ArenaPlacement& p,
                          std::uint64_t alignment) {
  ASSERT_EQ(p.offset.size(), items.size());
  std::uint64_t live_most = 0;
  for (int layer = -2; layer < 64; ++layer) {
    std::uint64_t live = 0;
    for (const ArenaItem& item : items)
      if (item.life.first <= layer && layer <= item.life.last) live += item.bytes;
    live_most = std::max(live_most, live);
  }
  EXPECT_GE(p.bytes, live_most);
  EXPECT_EQ(peakLiveBytes(items), live_most);
  for (std::size_t a = 0; a < items.size(); ++a) {
    EXPECT_EQ(p.offset[a] % alignment, 0u) << a;
    EXPECT_LE(p.offset[a] + items[a].bytes, p.bytes) << a;
    for (std::size_t b = a + 1; b < items.size(); ++b) {
      const bool together =
          items[a].life.first <= items[b].life.last && items[b].life.first <= items[a].life.last;
      const bool share = items[a].bytes > 0 && items[b].bytes > 0 &&
                         p.offset[a] < p.offset[b] + items[b].bytes &&
                         p.offset[b] < p.offset[a] + items[a].bytes;
      EXPECT_FALSE(together && share) << "items " << a << " and " << b;
      EXPECT_EQ(bytesOverlap(items, p, static_cast<int>(a), static_cast<int>(b)), share);
    }
  }
}

TEST(ArenaPlan, ItemsLiveTogetherNeverShareBytes) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<ArenaItem> items;
    const int n = 1 + static_cast<int>(rng() % 60);
    for (int i = 0; i < n; ++i) {
      const int first = static_cast<int>(rng() % 60) - 1;
      const int last = first + static_cast<int>(rng() % 8);
      items.push_back(ArenaItem{rng() % 5 == 0 ? 0u : 1 + rng() % 5000, Lifetime{first, last}});
    }
    for (std::uint64_t alignment : {1u, 128u, 4096u}) {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", alignment " + std::to_string(alignment));
      expectValidPlacement(items, placeInArena(items, alignment), alignment);
    }
  }
}

// Two items of half the size, live together after a large one has died, sit side by side
// in its bytes: the slots of tensor_plan.h would give one of them a second allocation.
TEST(ArenaPlan, ItemsFillTheBytesOfOnesThatDied) {
  const std::vector<ArenaItem> items{{1024, {0, 0}}, {512, {1, 2}}, {512, {2, 3}}, {256, {3, 3}}};
  const ArenaPlacement p = placeInArena(items, 256);
  expectValidPlacement(items, p, 256);
  EXPECT_EQ(p.bytes, 1024u);
}

// An item whose lifetime overlaps every other never shares: the arena is the sum.
TEST(ArenaPlan, ItemsAllLiveAtOnceAreStacked) {
  const std::vector<ArenaItem> items{{100, {0, 5}}, {300, {2, 3}}, {200, {3, 9}}};
  const ArenaPlacement p = placeInArena(items, 64);
  expectValidPlacement(items, p, 64);
  EXPECT_EQ(p.bytes, 128u + 320u + 256u);  // each rounded up to the alignment
}

TEST(ArenaPlan, RefusesAZeroAlignmentAndALifetimeThatEndsFirst) {
  EXPECT_THROW(placeInArena({{16, {0, 1}}}, 0), std::invalid_argument);
  EXPECT_THROW(placeInArena({{16, {2, 1}}}, 64), std::invalid_argument);
  EXPECT_EQ(placeInArena({}, 64).bytes, 0u);
}

}  // namespace
}  // namespace banet::model
