#include "bench/banet_bench/stream.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "banet/banet.h"
#include "bench/banet_bench/measure.h"

namespace banet::bench {
namespace {

using Clock = std::chrono::steady_clock;

void check(banet_status status, const char* call) {
  if (status != BANET_OK)
    throw std::runtime_error(std::string(call) + ": " + banet_status_name(status) + ": " +
                             banet_last_error());
}

struct ContextDeleter {
  void operator()(banet_context* c) const { banet_destroy(c); }
};
using Context = std::unique_ptr<banet_context, ContextDeleter>;

Context create(const BenchOptions& o, int in_flight) {
  banet_options options;
  banet_options_init(&options);
  options.config = o.config.empty() ? nullptr : o.config.c_str();
  options.max_frames_in_flight = in_flight;
  banet_context* c = nullptr;
  check(banet_create(o.model.c_str(), &options, &c), "banet_create");
  return Context(c);
}

banet_image image(const ops::HostImage& h) {
  return {h.width, h.height, h.stride, BANET_PIXEL_RGB8, h.data};
}

// Two different pairs of one size: the bench's random pair, and the same with left and right
// exchanged.
struct Inputs {
  Inputs(int width, int height) : pair(width, height) {
    images[0][0] = image(pair.left());
    images[0][1] = image(pair.right());
    images[1][0] = images[0][1];
    images[1][1] = images[0][0];
  }
  StereoPair pair;
  banet_image images[2][2];  // [which pair][left, right]
};

banet_outputs outputsInto(std::vector<float>& plane, int width, int height) {
  plane.assign(static_cast<std::size_t>(width) * height, 0.0f);
  banet_outputs out;
  banet_outputs_init(&out);
  out.disparity = {plane.data(), static_cast<std::ptrdiff_t>(width * sizeof(float))};
  return out;
}

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

StreamResult measureStream(const BenchOptions& o, int width, int height) {
  StreamResult r;
  r.width = width;
  r.height = height;
  r.frames = o.stream;
  r.in_flight = o.stream_in_flight;
  // BANET_DEVICE is how the C API takes a device spec (banet_options has no string for it).
  if (!o.device.empty()) setenv("BANET_DEVICE", o.device.c_str(), 1);
  const Inputs in(width, height);

  // Synchronous: one banet_compute after the other (after one untimed frame per pair).
  Context sync = create(o, 1);
  banet_device_info info{};
  info.struct_size = sizeof(info);
  check(banet_get_device_info(sync.get(), &info), "banet_get_device_info");
  r.device = info.name;
  std::vector<float> expected[2];
  for (int p = 0; p < 2; ++p) {
    const banet_outputs out = outputsInto(expected[p], width, height);
    check(banet_compute(sync.get(), &in.images[p][0], &in.images[p][1], &out), "banet_compute");
  }
  std::vector<float> scratch;
  const banet_outputs scratch_out = outputsInto(scratch, width, height);
  auto t0 = Clock::now();
  for (int i = 0; i < r.frames; ++i)
    check(banet_compute(sync.get(), &in.images[i % 2][0], &in.images[i % 2][1], &scratch_out),
          "banet_compute");
  r.sync_fps = r.frames / seconds(t0);
  sync.reset();

  // Asynchronous: keep `in_flight` frames submitted, wait for the oldest, check it.
  Context async = create(o, r.in_flight);
  std::vector<std::vector<float>> planes(static_cast<std::size_t>(r.in_flight));
  std::vector<banet_outputs> outs;
  for (auto& plane : planes) outs.push_back(outputsInto(plane, width, height));
  check(banet_compute(async.get(), &in.images[0][0], &in.images[0][1], &outs[0]),
        "banet_compute");  // untimed: allocates the tensors
  int submitted = 0, completed = 0;
  t0 = Clock::now();
  while (completed < r.frames) {
    if (submitted < r.frames && submitted - completed < r.in_flight) {
      const int slot = submitted % r.in_flight, p = submitted % 2;
      check(banet_submit(async.get(), &in.images[p][0], &in.images[p][1], &outs[slot], nullptr),
            "banet_submit");
      ++submitted;
      continue;
    }
    std::uint64_t id = 0;
    check(banet_wait(async.get(), &id), "banet_wait");
    if (id != static_cast<std::uint64_t>(completed + 1)) ++r.out_of_order;
    const std::vector<float>& got = planes[static_cast<std::size_t>(completed % r.in_flight)];
    const std::vector<float>& want = expected[completed % 2];
    if (std::memcmp(got.data(), want.data(), want.size() * sizeof(float)) != 0) ++r.mismatches;
    ++completed;
  }
  r.async_fps = r.frames / seconds(t0);
  return r;
}

void printStream(const std::vector<StreamResult>& results) {
  if (results.empty()) return;
  std::printf("stream on %s: frames/s through the C API, two alternating pairs\n",
              results.front().device.c_str());
  std::printf("%-10s %7s %14s %15s %9s %8s %s\n", "size", "frames", "sync (compute)",
              "async (submit)", "in flight", "async/sync", "bit-identical");
  for (const StreamResult& r : results) {
    const std::string size = std::to_string(r.width) + "x" + std::to_string(r.height);
    std::printf("%-10s %7d %14.2f %15.2f %9d %9.2fx %s\n", size.c_str(), r.frames, r.sync_fps,
                r.async_fps, r.in_flight, r.async_fps / r.sync_fps,
                r.mismatches == 0 && r.out_of_order == 0
                    ? "yes"
                    : ("NO: " + std::to_string(r.mismatches) + " differ, " +
                       std::to_string(r.out_of_order) + " out of order")
                          .c_str());
  }
}

nlohmann::json streamJson(const std::vector<StreamResult>& results) {
  nlohmann::json j;
  j["device"] = results.empty() ? std::string() : results.front().device;
  for (const StreamResult& r : results)
    j["sizes"].push_back({{"width", r.width},
                          {"height", r.height},
                          {"frames", r.frames},
                          {"in_flight", r.in_flight},
                          {"sync_fps", r.sync_fps},
                          {"async_fps", r.async_fps},
                          {"mismatches", r.mismatches},
                          {"out_of_order", r.out_of_order}});
  return j;
}

}  // namespace banet::bench
