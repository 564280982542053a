// The sizes of the public structs as the first release declared them. A caller built
// against that header passes these sizes; the library then reads and writes only the
// fields that release had (include/banet/banet.h: "structs that may grow start with their
// size"). Every field added later starts at or after the old size, so it never lies in the
// old struct's tail padding (whose bytes a caller need not have set).
#pragma once

#include <cstddef>

#include "banet/banet.h"

namespace banet::api {

namespace v0_1 {

struct Options {
  size_t struct_size;
  banet_device_kind device;
  int platform_index;
  int device_index;
  banet_precision precision;
  const char* cache_dir;
  int profiling;
};

struct Timings {
  size_t struct_size;
  double total_ms;
  double stage_ms[BANET_STAGE_COUNT];
};

}  // namespace v0_1

constexpr std::size_t kOptionsSizeV0_1 = sizeof(v0_1::Options);
// banet_options as it was with the kernel-configuration fields, before max_frames_in_flight.
constexpr std::size_t kOptionsSizeWithConfig = offsetof(banet_options, max_frames_in_flight);
static_assert(kOptionsSizeWithConfig == offsetof(banet_options, tiles) + sizeof(banet_tiles),
              "banet_options: max_frames_in_flight must follow tiles directly");
static_assert(kOptionsSizeWithConfig % alignof(banet_options) == 0,
              "banet_options: the struct with the configuration fields had tail padding");
constexpr std::size_t kTimingsSizeV0_1 = sizeof(v0_1::Timings);

static_assert(offsetof(banet_options, profiling) == offsetof(v0_1::Options, profiling),
              "banet_options: the first release's fields moved");
static_assert(offsetof(banet_options, config) >= kOptionsSizeV0_1,
              "banet_options: a new field lies inside the first release's struct");
static_assert(offsetof(banet_timings, stage_ms) == offsetof(v0_1::Timings, stage_ms),
              "banet_timings: the first release's fields moved");
static_assert(offsetof(banet_timings, source) >= kTimingsSizeV0_1,
              "banet_timings: a new field lies inside the first release's struct");

// Whether a caller's struct of `struct_size` bytes holds the field ending at `end`.
constexpr bool holds(std::size_t struct_size, std::size_t end) {
  return struct_size >= end;
}

}  // namespace banet::api
