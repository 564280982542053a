// Timing of the network: start-up phases, and per size the wall time of compute() plus
// every kernel launch from profiling events.
#pragma once

#include <memory>
#include <string>

#include "bench/banet_bench/options.h"
#include "bench/banet_bench/results.h"
#include "host/model/network.h"
#include "host/runtime/runtime.h"

namespace banet::bench {

// A synthetic stereo pair (a random texture and its copy shifted by 8 px), so every run
// sees the same input.
class StereoPair {
 public:
  StereoPair(int width, int height);
  ops::HostImage left() const;
  ops::HostImage right() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> left_, right_;
};

// The runtime and model a bench run uses, created while the start-up is timed.
struct Session {
  std::unique_ptr<runtime::Runtime> rt;
  std::unique_ptr<model::Network> net;
  StartupPhase startup;
  std::uint64_t weight_bytes = 0;
  // The size the tensors are allocated for, and the allocation that size caused.
  std::pair<int, int> size{0, 0};
  std::uint64_t size_bytes = 0;
};

// Runtime (profiling on), load, one compute() at `first_size`, each phase timed.
Session startSession(const BenchOptions& options, std::pair<int, int> first_size);

// `warmup` untimed passes (the first one at a new size allocates and builds), then `runs`
// timed ones; per launch the median event time over the runs.
SizeResult measureSize(Session& session, int width, int height, int warmup, int runs);

// One compute() of `pair` into `disparity`: its wall time in ms (upload, every launch, one
// wait, read-back). The launch records stay in the runtime for the caller to take.
double timedPass(Session& session, const StereoPair& pair, std::vector<float>& disparity);

}  // namespace banet::bench
