// What a banet_context holds: its own OpenCL runtime (device, queue, programs), the model
// on it, the frames in flight, the last run's timings, and the flag that makes concurrent
// use answer BANET_BUSY.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "banet/banet.h"
#include "host/api/arguments.h"
#include "host/model/network.h"
#include "host/model/safetensors.h"
#include "host/runtime/kernel_config.h"
#include "host/runtime/runtime.h"

struct banet_context {
  // `config` must be resolved for the runtime's device (Runtime::resolve).
  banet_context(std::unique_ptr<banet::runtime::Runtime> runtime, bool profiling,
                const banet::KernelConfig& config, const banet::model::SafeTensors& weights);
  ~banet_context();  // waits for the frames in flight

  std::unique_ptr<banet::runtime::Runtime> runtime;  // declared first: outlives the model
  banet::model::Network model;
  bool profiling = false;
  banet_timings timings{};  // of the last successful banet_compute or banet_wait

  // banet_submit .. banet_wait: the frames in flight, oldest first.
  struct FrameInFlight {
    std::uint64_t id = 0;
    banet::model::NetworkFrame pass;
    std::chrono::steady_clock::time_point submitted;
  };
  std::deque<FrameInFlight> frames_in_flight;
  // Passes of waited frames, whose pixel copies keep their capacity for the next submit.
  std::vector<banet::model::NetworkFrame> spare_passes;
  void recycle(banet::model::NetworkFrame&& pass) {
    if (spare_passes.size() < max_frames_in_flight) spare_passes.push_back(std::move(pass));
  }
  std::size_t max_frames_in_flight = 2;  // banet_options.max_frames_in_flight, resolved
  std::uint64_t next_frame_id = 1;

  // Held by the call that uses the context; a second thread finds it set and returns
  // BANET_BUSY instead of waiting. Mutable: const calls (device info, timings) take it too.
  mutable std::atomic<bool> busy{false};
  // Tests only (host/api/test_hooks.h): runs inside banet_compute while it holds the context.
  std::function<void()> compute_hook;
};

namespace banet::api {

constexpr const char* kBusy = "the context is in use by another thread";

// InvalidArgument for a NULL context.
void requireContext(const banet_context* context);
// Creates the context (host/api/c_api.cpp); *out stays NULL on failure.
banet_status createContext(const model::SafeTensors& weights, const ContextOptions& options,
                           banet_context** out);
// "2 frames are in flight: banet_wait for them first".
std::string framesInFlight(const banet_context& context);

// Try-lock of a context's busy flag for the lifetime of a call.
class ContextLock {
 public:
  explicit ContextLock(const banet_context& context) noexcept
      : flag_(context.busy), owned_(!flag_.exchange(true, std::memory_order_acquire)) {}
  ~ContextLock() {
    if (owned_) flag_.store(false, std::memory_order_release);
  }
  ContextLock(const ContextLock&) = delete;
  ContextLock& operator=(const ContextLock&) = delete;
  bool owned() const { return owned_; }

 private:
  std::atomic<bool>& flag_;
  bool owned_;
};

}  // namespace banet::api
