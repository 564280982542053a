// banet_bench's command line (the grammar of host/tools/cli/command_line.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "host/model/network.h"

namespace banet::bench {

struct BenchOptions {
  std::string model = "tests/data/banet2d_fixture_weights.safetensors";
  std::vector<std::pair<int, int>> sizes;  // width, height; empty = the three defaults
  int warmup = 1;
  int runs = 3;
  std::string json_path;
  std::string plot_path;
  std::string device;  // Runtime device spec; empty = BANET_DEVICE, then auto
  std::string config;  // RuntimeOptions::config; empty = BANET_CONFIG, then auto
  model::ExpandFusion fusion = model::NetworkOptions().expand_fusion;
  bool no_project_fusion = false;  // depthwise convs and projections as two launches each
  bool startup_probe = false;      // internal: the second process of the warm start-up
  std::string kernel_cache_dir;    // Runtime cache_dir (BANet-CL's program binary cache)
  bool fresh_pocl_cache = false;   // internal (probe): start on an empty POCL_CACHE_DIR
  bool peak_only = false;          // measure and print the device peaks, nothing else
  bool no_startup = false;         // keep the caches as found, no cold start-up probes
  bool pass_per_line = false;      // one timed pass per stdin line (pass_server.h)
  int stream = 0;                  // > 0: frames/s sync vs async over this many frames only
  int stream_in_flight = 2;        // the asynchronous run's banet_options.max_frames_in_flight
  bool help = false;
};

// The paper's latency size, Scene Flow, KITTI.
std::vector<std::pair<int, int>> defaultSizes();

// Throws std::invalid_argument with a message naming the bad argument.
BenchOptions parseOptions(int argc, char** argv);
void printUsage();

}  // namespace banet::bench
