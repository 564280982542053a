// Soak: many frames through one context, with the size changing (and some invalid calls
// between), must not grow the process or the device memory, and a repeated input must
// give the same bits every time; contexts on several threads at once agree bit for bit.
// The OpenCL memory alive is counted by the interposer (cl_interposer.h), not by the
// library. Env BANET_SOAK_FRAMES (default 1000) and BANET_SOAK_SIZE (the generated pair's
// size, default 40x56; 512x512 for the run recorded in docs/reliability.md).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "banet/banet.h"
#include "tests/api/api_test_support.h"
#include "tests/fault/cl_interposer.h"

namespace banet_api_test {
namespace {

#if defined(__SANITIZE_ADDRESS__)  // g++
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

long envLong(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atol(v) : fallback;
}

std::size_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

std::size_t median(std::vector<std::size_t> values) {
  if (values.empty()) return 0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

std::size_t highest(const std::vector<std::size_t>& values) {
  return values.empty() ? 0 : *std::max_element(values.begin(), values.end());
}

// A random-texture pair whose right view is the left shifted by 3 pixels.
Pair generatedPair(int width, int height) {
  Pair p;
  p.width = width;
  p.height = height;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  p.left.resize(static_cast<std::size_t>(width) * height * 3);
  for (auto& v : p.left) v = static_cast<std::uint8_t>(byte(rng));
  p.right.assign(p.left.size(), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 3; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        p.right[(y * width + x - 3) * 3 + c] = p.left[(y * width + x) * 3 + c];
  return p;
}

struct Frame {
  std::string name;
  const Pair* left_of;     // the pair the left image comes from
  const Pair* right_of;    // and the right; another size: a mismatched (invalid) pair
  int width_override = 0;  // nonzero: claim this width (invalid below 32)
};

banet_status compute(banet_context* context, const Frame& f, std::vector<float>& out,
                     std::string& error) {
  banet_image l = f.left_of->leftImage(), r = f.right_of->rightImage();
  if (f.width_override != 0) l.width = r.width = f.width_override;
  Plane plane(f.left_of->width, f.left_of->height);
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = plane.plane();
  const banet_status s = banet_compute(context, &l, &r, &outputs);
  error = s == BANET_OK ? "" : banet_last_error();
  out = plane.dense();
  return s;
}

TEST(Soak, ThousandFramesOfChangingSizesStayFlatAndRepeatBitForBit) {
  // Under AddressSanitizer 200 frames (25 cycles): what is checked there (the bits of every
  // cycle, device memory to the byte, LeakSanitizer at exit) needs no more, and the RSS
  // trend, which does, is the plain build's (below); 1000 took 109 s of CI's time there.
  const long frames = envLong("BANET_SOAK_FRAMES", kAddressSanitizer ? 200 : 1000);
  int gw = 40, gh = 56;
  if (const char* s = std::getenv("BANET_SOAK_SIZE")) {
    ASSERT_EQ(std::sscanf(s, "%dx%d", &gw, &gh), 2) << "BANET_SOAK_SIZE=" << s;
  }
  cl_fault::recordCalls(false);  // a million calls: count, do not keep
  const Pair& small = fixture("64x96").pair;
  const Pair& padded = fixture("75x209").pair;
  const Pair generated = generatedPair(gw, gh);
  const std::vector<Frame> cycle = {
      {"64x96", &small, &small},
      {"75x209", &padded, &padded},
      {"generated", &generated, &generated},
      {"31 wide (invalid)", &small, &small, 31},
      {"64x96", &small, &small},
      {"mismatched sizes (invalid)", &small, &padded},
      {"generated", &generated, &generated},
      {"75x209", &padded, &padded},
  };
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  std::map<std::string, std::vector<float>> first;  // first output per valid input
  // Host memory settles over the first cycles: on PoCL tensors are host memory, and glibc
  // keeps freed blocks of a plan for the next one (its mmap threshold grows as big blocks
  // are freed), so RSS climbs to a plateau and then moves around it (at 512x512, single
  // cycles 15 MiB above it). A leak is a trend: the median RSS of the last fifth of the
  // run is compared with that of the fifth after the warm-up (the first fifth).
  const long cycle_length = static_cast<long>(cycle.size());
  const long fifth = std::max(cycle_length, frames / 5 / cycle_length * cycle_length);
  ASSERT_GE(frames, 3 * fifth) << "BANET_SOAK_FRAMES too small for a warm-up and two windows";
  std::vector<std::size_t> early_rss, late_rss;
  std::size_t warm_device = 0, peak_device = 0;
  int invalid = 0;
  std::printf("frame    RSS (MiB)   OpenCL memory alive (MiB)\n");
  for (long i = 0; i < frames; ++i) {
    const Frame& f = cycle[static_cast<std::size_t>(i % cycle_length)];
    std::vector<float> out;
    std::string error;
    const banet_status s = compute(context.get(), f, out, error);
    const bool expect_invalid = f.width_override != 0 || f.left_of != f.right_of;
    if (expect_invalid) {
      ASSERT_EQ(s, BANET_INVALID_ARGUMENT) << "frame " << i << " " << f.name << ": " << error;
      ++invalid;
    } else {
      ASSERT_EQ(s, BANET_OK) << "frame " << i << " " << f.name << ": " << error;
      auto [it, inserted] = first.emplace(f.name, out);
      if (!inserted) {
        ASSERT_TRUE(it->second == out) << "frame " << i << " " << f.name << " changed";
      }
    }
    // Measured at the end of a cycle, where the plan held is always the same size.
    const long done = i + 1;
    if (done % cycle_length != 0) continue;
    const std::size_t rss = residentBytes(), device = cl_fault::liveMemoryBytes();
    if (done == fifth) warm_device = device;
    if (done > fifth) peak_device = std::max(peak_device, device);
    if (done > fifth && done <= 2 * fifth) early_rss.push_back(rss);
    if (done > frames - fifth) late_rss.push_back(rss);
    if (done % 100 == 0 || done == fifth)
      std::printf("%5ld    %9.1f   %9.3f\n", done, rss / 1048576.0, device / 1048576.0);
  }
  cl_fault::recordCalls(true);
  const double early = median(early_rss) / 1048576.0, late = median(late_rss) / 1048576.0;
  std::printf(
      "%ld frames (%d invalid, refused); median RSS in frames %ld-%ld: %.1f MiB "
      "(highest %.1f), in the last %ld: %.1f MiB (highest %.1f)\n",
      frames, invalid, fifth + 1, 2 * fifth, early, highest(early_rss) / 1048576.0, fifth, late,
      highest(late_rss) / 1048576.0);
  std::fflush(stdout);
  // Device memory: the same plan at the same point of the cycle, to the byte.
  EXPECT_EQ(peak_device, warm_device);
  // 4 MiB between windows 3/5 of the run apart: a leak of 7 kB per frame over 1000 frames
  // (one 64x96 disparity plane is 24 kB). Under AddressSanitizer RSS is its allocator's:
  // freed blocks wait in its quarantine (256 MiB) before reuse, so RSS climbs for the whole
  // run (535 -> 557 MiB here, clang 14); there LeakSanitizer's exit check finds what is
  // lost, and the plain build, which CI runs too, this trend.
  if (!kAddressSanitizer) {
    EXPECT_LE(late, early + 4.0) << "RSS grew";
  }
}

// Four threads, each with a context of its own, 100 frames each, at once: the same bits as
// a run on the main thread.
TEST(Soak, FourContextsOnFourThreadsAgreeBitForBit) {
  const Pair& p = fixture("64x96").pair;
  ContextPtr main_context = createContext();
  ASSERT_TRUE(main_context);
  const std::vector<float> expected = disparity(main_context.get(), p);
  main_context.reset();
  constexpr int kThreads = 4, kFrames = 100;
  std::vector<int> mismatches(kThreads, 0), failures(kThreads, 0);
  std::vector<std::string> errors(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      banet_options options;
      banet_options_init(&options);
      banet_context* context = nullptr;
      if (banet_create(weightsPath().c_str(), &options, &context) != BANET_OK) {
        errors[t] = banet_last_error();
        failures[t] = kFrames;
        return;
      }
      const Frame f{"64x96", &p, &p};
      for (int i = 0; i < kFrames; ++i) {
        std::vector<float> out;
        std::string error;
        if (compute(context, f, out, error) != BANET_OK) {
          ++failures[t];
          errors[t] = error;
        } else if (out != expected) {
          ++mismatches[t];
        }
      }
      banet_destroy(context);
    });
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(failures[t], 0) << "thread " << t << ": " << errors[t];
    EXPECT_EQ(mismatches[t], 0) << "thread " << t;
  }
  EXPECT_EQ(cl_fault::liveObjects(), 0u);
}

}  // namespace
}  // namespace banet_api_test
