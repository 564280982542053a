// Fault injection over a whole context's life: banet_create + 3 × banet_compute +
// banet_destroy (or, in the frames scenario, 3 × two frames in flight through
// banet_submit / banet_wait in place of each compute), run again with one OpenCL call
// failed. Every such run must end cleanly:
// a device status (never an input error or a bug) with a message naming the call, no
// OpenCL object left alive, no crash (and in the sanitizer build no leak or memory error);
// a compute after the failed one on the same context gives the reference bits.
//
// Which calls are failed (env BANET_FAULT_SWEEP):
//  - "sites" (default, CI): every call site once — the first call from each place in the
//    library (entry point and return address) in create, in the later computes, in
//    destroy, and in the first compute where it is not a later compute's site (the lazy
//    set-up: plan buffers, kernels). Repeats from one site differ only in arguments.
//  - "all" (by hand: about an hour a scenario, three times that under ASan): every call.
//    BANET_FAULT_SLICE=K/N fails only the calls whose index in the sweep's list is K mod N,
//    so that the whole sweep can run in pieces (docs/reliability.md).
// A fault in create, the first compute or destroy gets a fresh context. The later
// computes, whose call sequences the test checks are identical, share one context: each
// fault there is followed by a compute that must give the reference bits.
#include <gtest/gtest.h>

#include <CL/cl_ext.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <unistd.h>

#include "banet/banet.h"
#include "tests/api/api_test_support.h"
#include "tests/fault/cl_interposer.h"

namespace banet_api_test {
namespace {

constexpr int kComputes = 3;
enum Phase { kCreate, kFirstCompute, kLaterComputes, kDestroy };
const char* const kPhaseNames[] = {"create", "first compute", "later computes", "destroy"};

struct Scenario {
  std::string name;
  banet_options options;
  int input_pad = 0, output_pad = 0;  // bytes per input row, floats per output row
  bool frames = false;  // each compute is two frames in flight (banet_submit / banet_wait)
  // The top-left crop of the fixture pair to run on (0: all of it). The calls do not
  // depend on the size; the time does (a compute in image storage on PoCL: 0.85 s at
  // 64x96, so its sweep runs at 32x32).
  int crop_width = 0, crop_height = 0;
};

Pair topLeftCrop(const Pair& pair, int width, int height) {
  if (width == 0) return pair;
  Pair crop;
  crop.width = width;
  crop.height = height;
  for (int y = 0; y < height; ++y) {
    const auto row = static_cast<std::ptrdiff_t>(y) * pair.width * 3;
    crop.left.insert(crop.left.end(), pair.left.begin() + row, pair.left.begin() + row + width * 3);
    crop.right.insert(crop.right.end(), pair.right.begin() + row,
                      pair.right.begin() + row + width * 3);
  }
  return crop;
}

struct Outcome {
  banet_status status = BANET_OK;  // the first failure of the compute (or its frames)
  std::string error;
  std::vector<float> disparity;  // frames: both frames' planes, one after the other
  // Frames: which frames (submission order) ended well, and each one's plane.
  std::vector<bool> frame_ok;
  std::vector<std::vector<float>> frame_disparity;
};

struct Run {
  Outcome create;
  std::vector<Outcome> computes;  // empty when create failed
  std::size_t live_after_destroy = 0;
  std::vector<std::size_t> phase_starts;  // call index where each compute and destroy began
  std::vector<double> phase_seconds;      // create, each compute, destroy
};

// The pair with padded rows in and out, so the strided copies are among the calls.
class PaddedPair {
 public:
  PaddedPair(const Pair& pair, int input_pad) : pair_(pair), row_(pair.width * 3 + input_pad) {
    left_.resize(static_cast<std::size_t>(row_) * pair.height);
    right_.resize(left_.size());
    for (int y = 0; y < pair.height; ++y) {
      std::memcpy(&left_[y * row_], &pair.left[y * pair.width * 3], pair.width * 3);
      std::memcpy(&right_[y * row_], &pair.right[y * pair.width * 3], pair.width * 3);
    }
  }
  Outcome compute(banet_context* context, int output_pad) const {
    banet_image l = pair_.leftImage(), r = pair_.rightImage();
    l.data = left_.data();
    r.data = right_.data();
    l.stride = r.stride = row_;
    Plane out(pair_.width, pair_.height, output_pad);
    banet_outputs outputs;
    banet_outputs_init(&outputs);
    outputs.disparity = out.plane();
    Outcome o;
    o.status = banet_compute(context, &l, &r, &outputs);
    if (o.status != BANET_OK) o.error = banet_last_error();
    o.disparity = out.dense();
    return o;
  }

  // Two frames submitted, then both waited for; a submit that fails leaves its frame out
  // of flight, a wait reports the oldest frame's end.
  Outcome computeFrames(banet_context* context, int output_pad) const {
    banet_image l = pair_.leftImage(), r = pair_.rightImage();
    l.data = left_.data();
    r.data = right_.data();
    l.stride = r.stride = row_;
    std::vector<Plane> planes(2, Plane(pair_.width, pair_.height, output_pad));
    Outcome o;
    o.frame_ok.assign(2, false);
    auto note = [&o](banet_status status) {
      if (status != BANET_OK && o.status == BANET_OK) {
        o.status = status;
        o.error = banet_last_error();
      }
      return status == BANET_OK;
    };
    std::vector<std::uint64_t> ids(2, 0);
    std::map<std::uint64_t, int> frame_of;  // frame id -> index
    for (int f = 0; f < 2; ++f) {
      banet_outputs outputs;
      banet_outputs_init(&outputs);
      outputs.disparity = planes[f].plane();
      if (note(banet_submit(context, &l, &r, &outputs, &ids[f]))) frame_of[ids[f]] = f;
    }
    for (std::size_t waits = frame_of.size(); waits > 0; --waits) {
      std::uint64_t id = 0;
      const bool ok = note(banet_wait(context, &id));
      EXPECT_EQ(frame_of.count(id), 1u) << "banet_wait returned frame " << id;
      if (frame_of.count(id) != 0) o.frame_ok[frame_of[id]] = ok;
    }
    for (const Plane& plane : planes) {
      o.frame_disparity.push_back(plane.dense());
      o.disparity.insert(o.disparity.end(), o.frame_disparity.back().begin(),
                         o.frame_disparity.back().end());
    }
    return o;
  }

 private:
  Pair pair_;  // a copy: a crop is a temporary
  int row_;
  std::vector<std::uint8_t> left_, right_;
};

// A life of `computes` computes (a fault's life ends one compute after the one it may fail:
// what comes later repeats what the reference life checked).
Run runLife(const Scenario& scenario, const PaddedPair& pair, int computes = kComputes) {
  Run run;
  banet_context* context = nullptr;
  auto clock = std::chrono::steady_clock::now();
  const auto lap = [&clock, &run] {
    const auto now = std::chrono::steady_clock::now();
    run.phase_seconds.push_back(std::chrono::duration<double>(now - clock).count());
    clock = now;
  };
  run.create.status = banet_create(weightsPath().c_str(), &scenario.options, &context);
  lap();
  if (run.create.status != BANET_OK) {
    run.create.error = banet_last_error();
    run.live_after_destroy = cl_fault::liveObjects();
    return run;
  }
  for (int i = 0; i < computes; ++i) {
    run.phase_starts.push_back(cl_fault::calls().size());
    run.computes.push_back(scenario.frames ? pair.computeFrames(context, scenario.output_pad)
                                           : pair.compute(context, scenario.output_pad));
    lap();
  }
  run.phase_starts.push_back(cl_fault::calls().size());
  banet_destroy(context);
  lap();
  run.live_after_destroy = cl_fault::liveObjects();
  return run;
}

// An OpenCL failure is a device status, never an input error or a bug, and the message
// names the call; "no platform" / "no device" from the first query of a list may also mean
// just that (BANET_DEVICE_NOT_FOUND).
void expectReported(const Outcome& o, const std::string& call) {
  const cl_int error = cl_fault::injectedError();
  if ((error == CL_PLATFORM_NOT_FOUND_KHR || error == CL_DEVICE_NOT_FOUND) &&
      o.status == BANET_DEVICE_NOT_FOUND)
    return;
  EXPECT_TRUE(o.status == BANET_OPENCL_ERROR || o.status == BANET_OUT_OF_MEMORY)
      << o.status << ": " << o.error;
  EXPECT_NE(o.error.find(call), std::string::npos) << o.error;
}

// A compute that succeeded gives the reference bits; one that failed was reported.
// Frames: one fault fails one frame at most, and the other frame gives the reference
// bits (a failed frame does not poison the next). Returns whether it failed.
bool checkCompute(const Outcome& o, const Outcome& reference, const std::string& call) {
  if (o.status == BANET_OK) {
    EXPECT_EQ(o.disparity, reference.disparity);
    return false;
  }
  expectReported(o, call);
  int failed_frames = 0;
  for (std::size_t f = 0; f < o.frame_ok.size(); ++f) {
    if (!o.frame_ok[f]) {
      ++failed_frames;
      continue;
    }
    EXPECT_EQ(o.frame_disparity[f], reference.frame_disparity[f]) << "frame " << f;
  }
  EXPECT_LE(failed_frames, 1) << "one fault failed both frames";
  return true;
}

// FNV-1a over the entry points' names in call order (not the sites: return addresses
// differ between builds). Slices of an `all` sweep run by different binaries fail the
// same calls when their fingerprints and call counts agree (docs/reliability.md).
std::uint64_t callSequenceFingerprint(const std::vector<cl_fault::Call>& calls) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const cl_fault::Call& call : calls)
    for (const char c : call.name + '\n') {
      hash ^= static_cast<unsigned char>(c);
      hash *= 1099511628211ull;
    }
  return hash;
}

struct Tally {
  int points = 0, failed_creates = 0, failed_computes = 0, absorbed = 0;
  std::set<std::string> absorbed_calls;  // failed without failing a call of the API
  void absorb(const std::string& call) {
    ++absorbed;
    absorbed_calls.insert(call);
  }
};

// One fresh life with call `index`, of phase `phase`, failed: it runs to the compute after
// the one the fault may fail (all of them for a fault in destroy).
void failOneCallOfALife(const Scenario& scenario, const PaddedPair& pair, const Run& reference,
                        const std::vector<cl_fault::Call>& calls, long index, Phase phase,
                        Tally& tally) {
  cl_fault::resetCalls();
  cl_fault::failCall(index);
  const int computes = phase == kCreate ? 1 : phase == kFirstCompute ? 2 : kComputes;
  const Run run = runLife(scenario, pair, computes);
  const std::string& call = cl_fault::injectedCall();
  SCOPED_TRACE(scenario.name + ": call " + std::to_string(index) + " (" + calls[index].name +
               ") failed");
  ++tally.points;
  ASSERT_EQ(call, calls[index].name) << "the call sequence is not deterministic";
  EXPECT_EQ(run.live_after_destroy, 0u) << "OpenCL objects leaked";
  if (run.create.status != BANET_OK) {
    ++tally.failed_creates;
    expectReported(run.create, call);
    return;
  }
  int failures = 0;
  for (std::size_t i = 0; i < run.computes.size(); ++i)
    failures += checkCompute(run.computes[i], reference.computes[i], call) ? 1 : 0;
  // The fault is one-shot: one compute at most fails, and the next one succeeds.
  EXPECT_LE(failures, 1);
  if (failures == 1)
    ++tally.failed_computes;
  else
    tally.absorb(call);
}

// The given calls of a later compute (indices within it) failed in turn on one context,
// each followed by a compute that must give the reference bits.
void failCallsOfALaterCompute(const Scenario& scenario, const PaddedPair& pair,
                              const Run& reference, const std::vector<long>& indices,
                              Tally& tally) {
  banet_context* context = nullptr;
  ASSERT_EQ(banet_create(weightsPath().c_str(), &scenario.options, &context), BANET_OK)
      << banet_last_error();
  auto compute = [&] {
    return scenario.frames ? pair.computeFrames(context, scenario.output_pad)
                           : pair.compute(context, scenario.output_pad);
  };
  ASSERT_EQ(compute().status, BANET_OK) << banet_last_error();
  for (long j : indices) {
    cl_fault::resetCalls();
    cl_fault::failCall(j);
    const Outcome faulty = compute();
    const std::string call = cl_fault::injectedCall();
    SCOPED_TRACE(scenario.name + ": call " + std::to_string(j) + " of a later compute (" + call +
                 ") failed");
    ++tally.points;
    ASSERT_FALSE(call.empty()) << "the call sequence is not deterministic";
    if (checkCompute(faulty, reference.computes[1], call))
      ++tally.failed_computes;
    else
      tally.absorb(call);
    cl_fault::resetCalls();
    const Outcome next = compute();
    EXPECT_EQ(next.status, BANET_OK) << next.error;
    EXPECT_EQ(next.disparity, reference.computes[1].disparity);
  }
  banet_destroy(context);
  EXPECT_EQ(cl_fault::liveObjects(), 0u) << "OpenCL objects leaked";
}

void sweep(const Scenario& scenario) {
  const PaddedPair pair(
      topLeftCrop(fixture("64x96").pair, scenario.crop_width, scenario.crop_height),
      scenario.input_pad);
  ASSERT_EQ(cl_fault::liveObjects(), 0u);
  runLife(scenario, pair);  // warms the kernel cache, if the scenario has one
  cl_fault::resetCalls();
  const Run reference = runLife(scenario, pair);
  const double life_seconds =
      std::accumulate(reference.phase_seconds.begin(), reference.phase_seconds.end(), 0.0);
  ASSERT_EQ(reference.create.status, BANET_OK) << reference.create.error;
  for (const Outcome& c : reference.computes) ASSERT_EQ(c.status, BANET_OK) << c.error;
  ASSERT_EQ(reference.live_after_destroy, 0u);
  const std::vector<cl_fault::Call> calls = cl_fault::calls();

  // Call index -> phase.
  const std::vector<std::size_t>& starts = reference.phase_starts;  // compute 0, 1, 2, destroy
  auto phaseOf = [&starts](std::size_t i) {
    if (i < starts[0]) return kCreate;
    if (i < starts[1]) return kFirstCompute;
    if (i < starts[kComputes]) return kLaterComputes;
    return kDestroy;
  };
  // The later computes make the same calls from the same places.
  const std::size_t later_calls = starts[2] - starts[1];
  ASSERT_EQ(starts[3] - starts[2], later_calls);
  for (std::size_t j = 0; j < later_calls; ++j)
    ASSERT_EQ(calls[starts[1] + j], calls[starts[2] + j]) << "call " << j;

  const char* mode_env = std::getenv("BANET_FAULT_SWEEP");
  const std::string mode = mode_env != nullptr ? mode_env : "sites";
  ASSERT_TRUE(mode == "sites" || mode == "all") << "BANET_FAULT_SWEEP=" << mode;
  // The calls to fail: indices of a life, and indices within the second compute.
  std::set<std::tuple<Phase, std::string, const void*>> sites;
  std::map<Phase, std::map<std::string, int>> entry_points;  // calls per entry point
  std::vector<long> life_calls, later_compute_calls;
  std::set<std::pair<std::string, const void*>> later_sites;
  for (std::size_t i = starts[1]; i < starts[2]; ++i)
    later_sites.emplace(calls[i].name, calls[i].site);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    const Phase phase = phaseOf(i);
    ++entry_points[phase][calls[i].name];
    bool new_site = sites.emplace(phase, calls[i].name, calls[i].site).second;
    if (phase == kFirstCompute && later_sites.count({calls[i].name, calls[i].site}) != 0)
      new_site = false;  // failed in a later compute instead
    if (phase == kLaterComputes) {
      if (i < starts[2] && (new_site || mode == "all"))
        later_compute_calls.push_back(static_cast<long>(i - starts[1]));
    } else if (new_site || mode == "all") {
      life_calls.push_back(static_cast<long>(i));
    }
  }
  // BANET_FAULT_SLICE=K/N: every N-th of the calls chosen, from the K-th.
  if (const char* slice_env = std::getenv("BANET_FAULT_SLICE")) {
    long k = -1, n = 0;
    char extra = 0;
    ASSERT_TRUE(std::sscanf(slice_env, "%ld/%ld%c", &k, &n, &extra) == 2 && n > 0 && k >= 0 &&
                k < n)
        << "BANET_FAULT_SLICE=" << slice_env << ": K/N with 0 <= K < N";
    std::size_t position = 0;
    const auto keep = [&](std::vector<long>& list) {
      std::vector<long> kept;
      for (long call : list)
        if (static_cast<long>(position++ % static_cast<std::size_t>(n)) == k) kept.push_back(call);
      list = std::move(kept);
    };
    keep(life_calls);
    keep(later_compute_calls);
    std::printf("%s: slice %ld of %ld: %zu + %zu calls to fail\n", scenario.name.c_str(), k, n,
                life_calls.size(), later_compute_calls.size());
  }
  std::printf(
      "%s: a life (create + %d computes + destroy) makes %zu failable OpenCL calls "
      "(sequence %016llx) from %zu sites, in %.2f s (create %.2f s, computes",
      scenario.name.c_str(), kComputes, calls.size(),
      static_cast<unsigned long long>(callSequenceFingerprint(calls)), sites.size(), life_seconds,
      reference.phase_seconds.front());
  for (int i = 1; i <= kComputes; ++i) std::printf(" %.2f", reference.phase_seconds[i]);
  std::printf(" s, destroy %.2f s)\n", reference.phase_seconds.back());
  for (const auto& [phase, names] : entry_points) {
    std::printf("  %-15s", kPhaseNames[phase]);
    for (const auto& [name, count] : names) std::printf(" %s×%d", name.c_str(), count);
    std::printf("\n");
  }
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  Tally tally;
  for (std::size_t k = 0; k < life_calls.size(); ++k) {
    if (k % 500 == 499) {
      std::printf("  %zu of %zu faults in fresh contexts\n", k + 1, life_calls.size());
      std::fflush(stdout);
    }
    failOneCallOfALife(scenario, pair, reference, calls, life_calls[k],
                       phaseOf(static_cast<std::size_t>(life_calls[k])), tally);
  }
  failCallsOfALaterCompute(scenario, pair, reference, later_compute_calls, tally);
  std::printf(
      "%s: %s: %d calls failed one at a time (create failed %d, a compute failed %d, "
      "absorbed %d), %.0f s\n",
      scenario.name.c_str(), mode.c_str(), tally.points, tally.failed_creates,
      tally.failed_computes, tally.absorbed,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  for (const std::string& call : tally.absorbed_calls)
    std::printf("  absorbed (the results were still right): %s\n", call.c_str());
}

banet_options defaults() {
  banet_options options;
  banet_options_init(&options);
  return options;
}

TEST(FaultSweep, BuffersWithoutACache) {
  sweep(Scenario{"buffers, no cache", defaults(), 5, 3});
}

// A kernel cache of this process's own, removed at the end.
class ScratchKernelCache {
 public:
  explicit ScratchKernelCache(const std::string& name)
      : path_((std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid())))
                  .string()) {}
  ~ScratchKernelCache() { std::filesystem::remove_all(path_); }
  const char* dir() const { return path_.c_str(); }

 private:
  std::string path_;
};

// The other paths: program binaries read from (and written to) the kernel cache, profiling
// events, and image tensors with their fills, writes and reads.
TEST(FaultSweep, ImagesWithTheKernelCacheAndProfiling) {
  const ScratchKernelCache cache("banet_fault_cache");
  banet_options options = defaults();
  options.cache_dir = cache.dir();
  options.profiling = 1;
  options.storage = BANET_STORAGE_IMAGE;
  Scenario scenario{"images, kernel cache, profiling", options, 0, 0};
  scenario.crop_width = scenario.crop_height = BANET_MIN_IMAGE_SIDE;
  sweep(scenario);
}

// Two frames in flight per compute: the submit and wait paths (non-blocking uploads and
// read-backs, flush, the read events), a fault in one frame with the other in flight.
// With the kernel cache: the programs' build from source is the buffer scenario's, and
// the `all` sweep fails about 9 700 calls of this scenario in fresh contexts, each after a
// create (-O2 sanitizer build: 1.8 s from source, 0.45 s from the cache in the images
// scenario).
TEST(FaultSweep, FramesInFlight) {
  const ScratchKernelCache cache("banet_fault_frames_cache");
  banet_options options = defaults();
  options.cache_dir = cache.dir();
  Scenario scenario{"frames in flight, kernel cache", options, 5, 3};
  scenario.frames = true;
  sweep(scenario);
}

}  // namespace
}  // namespace banet_api_test
