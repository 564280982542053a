// banet_bench --stream N: frames per second through the C API, synchronous (banet_compute,
// one frame at a time) against asynchronous (banet_submit / banet_wait with frames in
// flight), on two alternating pairs, every asynchronous result checked bit for bit against
// the synchronous one of its pair.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/banet_bench/options.h"

namespace banet::bench {

struct StreamResult {
  std::string device;  // banet_get_device_info's name
  int width = 0, height = 0;
  int frames = 0;
  int in_flight = 0;     // banet_options.max_frames_in_flight of the asynchronous run
  double sync_fps = 0;   // frames / wall time of the synchronous run
  double async_fps = 0;  // the same for the asynchronous run
  int mismatches = 0;    // asynchronous frames not bit-identical to banet_compute's
  int out_of_order = 0;  // frames banet_wait returned out of submission order
};

// Throws std::runtime_error with the C API's message on any failure.
StreamResult measureStream(const BenchOptions& options, int width, int height);
void printStream(const std::vector<StreamResult>& results);
nlohmann::json streamJson(const std::vector<StreamResult>& results);

}  // namespace banet::bench
