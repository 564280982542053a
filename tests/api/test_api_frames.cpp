// Tests of the asynchronous frames of the C API (banet_submit / banet_wait in
// include/banet/banet.h): results bit-identical to banet_compute, delivered in order, the
// bound on frames in flight, bad inputs, failures that do not poison the next frame, and
// what destroy and a size change do to frames in flight.
#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "banet/banet.h"
#include "host/api/struct_versions.h"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// The fixture pair with its images swapped: a second, different valid pair of one size.
Pair swapped(const Pair& p) {
  Pair s = p;
  std::swap(s.left, s.right);
  return s;
}

// One frame's output memory: planes with slack between rows, so a write past a row shows.
struct FrameOutputs {
  FrameOutputs(int width, int height) : disparity(width, height, 3), confidence(width, height, 1) {
    banet_outputs_init(&outputs);
    outputs.disparity = disparity.plane();
    outputs.confidence = confidence.plane();
  }
  FrameOutputs(const FrameOutputs&) = delete;  // `outputs` points into the planes
  FrameOutputs& operator=(const FrameOutputs&) = delete;
  Plane disparity, confidence;
  banet_outputs outputs;
};

struct Expected {
  std::vector<float> disparity, confidence;
};

Expected computeSync(banet_context* context, const Pair& pair) {
  FrameOutputs out(pair.width, pair.height);
  const banet_image l = pair.leftImage(), r = pair.rightImage();
  EXPECT_EQ(banet_compute(context, &l, &r, &out.outputs), BANET_OK) << banet_last_error();
  return {out.disparity.dense(), out.confidence.dense()};
}

banet_status submit(banet_context* context, const Pair& pair, FrameOutputs& out,
                    std::uint64_t* id = nullptr) {
  const banet_image l = pair.leftImage(), r = pair.rightImage();
  return banet_submit(context, &l, &r, &out.outputs, id);
}

// The acceptance run: 50 frames alternating two pairs, two in flight, each result equal bit
// for bit to banet_compute's on its pair, in submission order, rows' slack untouched.
TEST(ApiFrames, FiftyFramesInFlightMatchComputeBitForBit) {
  const Pair a = fixture("64x96").pair, b = swapped(a);
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const Expected expected[2] = {computeSync(context.get(), a), computeSync(context.get(), b)};
  ASSERT_FALSE(sameBits(expected[0].disparity, expected[1].disparity));  // the pairs differ

  std::array<FrameOutputs, 2> slots = {FrameOutputs(a.width, a.height),
                                       FrameOutputs(a.width, a.height)};
  constexpr int kFrames = 50;
  int submitted = 0, completed = 0;
  auto waitOldest = [&] {
    std::uint64_t id = 0;
    ASSERT_EQ(banet_wait(context.get(), &id), BANET_OK) << banet_last_error();
    ASSERT_EQ(id, static_cast<std::uint64_t>(completed + 1)) << "frames out of order";
    const FrameOutputs& out = slots[completed % 2];
    const Expected& want = expected[completed % 2];
    EXPECT_TRUE(sameBits(out.disparity.dense(), want.disparity)) << "frame " << id;
    EXPECT_TRUE(sameBits(out.confidence.dense(), want.confidence)) << "frame " << id;
    EXPECT_TRUE(out.disparity.gapsUntouched() && out.confidence.gapsUntouched());
    ++completed;
  };
  while (completed < kFrames) {
    if (submitted < kFrames && submitted - completed < 2) {
      std::uint64_t id = 0;
      ASSERT_EQ(submit(context.get(), submitted % 2 == 0 ? a : b, slots[submitted % 2], &id),
                BANET_OK)
          << banet_last_error();
      EXPECT_EQ(id, static_cast<std::uint64_t>(submitted + 1));
      ++submitted;
    } else {
      waitOldest();
    }
  }
}

TEST(ApiFrames, OneFrameMoreThanTheBoundIsBusyAndChangesNothing) {
  const Pair p = fixture("64x96").pair;
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const Expected want = computeSync(context.get(), p);
  FrameOutputs first(p.width, p.height), second(p.width, p.height), third(p.width, p.height);
  ASSERT_EQ(submit(context.get(), p, first), BANET_OK) << banet_last_error();
  ASSERT_EQ(submit(context.get(), p, second), BANET_OK) << banet_last_error();
  std::uint64_t id = 99;
  EXPECT_EQ(submit(context.get(), p, third, &id), BANET_BUSY);
  EXPECT_NE(std::string(banet_last_error()).find("2 frames are in flight"), std::string::npos)
      << banet_last_error();
  EXPECT_EQ(id, 99u);  // untouched
  // banet_compute waits for nobody: it is refused while frames are in flight.
  EXPECT_EQ(banet_compute(context.get(), nullptr, nullptr, &third.outputs), BANET_BUSY);
  ASSERT_EQ(banet_wait(context.get(), &id), BANET_OK) << banet_last_error();
  EXPECT_EQ(id, 1u);
  ASSERT_EQ(submit(context.get(), p, third, &id), BANET_OK) << banet_last_error();
  EXPECT_EQ(id, 3u);  // the refused submit took no number
  for (std::uint64_t expected_id : {2u, 3u}) {
    ASSERT_EQ(banet_wait(context.get(), &id), BANET_OK) << banet_last_error();
    EXPECT_EQ(id, expected_id);
  }
  for (const FrameOutputs* out : {&first, &second, &third})
    EXPECT_TRUE(sameBits(out->disparity.dense(), want.disparity));
  EXPECT_EQ(banet_wait(context.get(), &id), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("no frame in flight"), std::string::npos);
  // With none in flight, banet_compute works again.
  EXPECT_TRUE(sameBits(computeSync(context.get(), p).disparity, want.disparity));
}

// Every bad input of banet_submit and banet_wait: a clean status and message, nothing in
// flight afterwards, and the next good frame is right.
TEST(ApiFrames, BadInputsAreRefusedAndDoNotPoisonTheNextFrame) {
  const Pair p = fixture("64x96").pair;
  const Pair other = fixture("75x209").pair;
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const Expected want = computeSync(context.get(), p);
  FrameOutputs out(p.width, p.height);
  const banet_image l = p.leftImage(), r = p.rightImage();

  struct Case {
    const char* what;
    banet_image left, right;
    banet_outputs outputs;
    const char* message;  // part of banet_last_error()
  };
  std::vector<Case> cases;
  auto add = [&](const char* what, const char* message, auto change) {
    Case c{what, l, r, out.outputs, message};
    change(c);
    cases.push_back(c);
  };
  add("mismatched sizes", "one size", [&](Case& c) { c.right = other.rightImage(); });
  add("too small", "32", [](Case& c) { c.left.width = c.right.width = 31; });
  add("too large", "32768", [](Case& c) { c.left.height = c.right.height = 40000; });
  add("short stride", "stride", [](Case& c) { c.left.stride = c.left.width * 3 - 1; });
  add("bad format", "format", [](Case& c) { storeInt(c.right.format, 7); });
  add("null pixels", "data", [](Case& c) { c.left.data = nullptr; });
  add("null disparity", "disparity", [](Case& c) { c.outputs.disparity.data = nullptr; });
  add("short output stride", "stride", [](Case& c) { c.outputs.confidence.stride = 4; });
  add("outputs struct_size", "struct_size", [](Case& c) { c.outputs.struct_size = 3; });
  for (const Case& c : cases) {
    std::uint64_t id = 77;
    EXPECT_EQ(banet_submit(context.get(), &c.left, &c.right, &c.outputs, &id),
              BANET_INVALID_ARGUMENT)
        << c.what;
    EXPECT_NE(std::string(banet_last_error()).find(c.message), std::string::npos)
        << c.what << ": " << banet_last_error();
    EXPECT_EQ(id, 77u) << c.what;
    EXPECT_EQ(banet_wait(context.get(), &id), BANET_INVALID_ARGUMENT) << c.what << ": in flight";
  }
  EXPECT_EQ(banet_submit(context.get(), nullptr, &r, &out.outputs, nullptr),
            BANET_INVALID_ARGUMENT);
  EXPECT_EQ(banet_submit(context.get(), &l, nullptr, &out.outputs, nullptr),
            BANET_INVALID_ARGUMENT);
  EXPECT_EQ(banet_submit(context.get(), &l, &r, nullptr, nullptr), BANET_INVALID_ARGUMENT);
  EXPECT_EQ(banet_submit(nullptr, &l, &r, &out.outputs, nullptr), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("context is NULL"), std::string::npos);
  EXPECT_EQ(banet_wait(nullptr, nullptr), BANET_INVALID_ARGUMENT);
  EXPECT_EQ(banet_wait(context.get(), nullptr), BANET_INVALID_ARGUMENT);

  std::uint64_t id = 0;
  ASSERT_EQ(submit(context.get(), p, out, &id), BANET_OK) << banet_last_error();
  EXPECT_EQ(id, 1u);  // no refused submit took a number
  ASSERT_EQ(banet_wait(context.get(), nullptr), BANET_OK) << banet_last_error();  // NULL id
  EXPECT_TRUE(sameBits(out.disparity.dense(), want.disparity));
  EXPECT_TRUE(sameBits(out.confidence.dense(), want.confidence));
}

TEST(ApiFrames, MaxFramesInFlightOption) {
  const Pair p = fixture("64x96").pair;
  banet_options options;
  banet_options_init(&options);
  EXPECT_EQ(options.max_frames_in_flight, 2);
  for (int bad : {-1, 17}) {
    options.max_frames_in_flight = bad;
    banet_context* context = nullptr;
    EXPECT_EQ(banet_create(weightsPath().c_str(), &options, &context), BANET_INVALID_ARGUMENT);
    EXPECT_NE(std::string(banet_last_error()).find("max_frames_in_flight " + std::to_string(bad)),
              std::string::npos)
        << banet_last_error();
    EXPECT_EQ(context, nullptr);
  }
  options.max_frames_in_flight = 1;
  ContextPtr one = createContext(&options);
  ASSERT_TRUE(one);
  FrameOutputs a(p.width, p.height), b(p.width, p.height);
  ASSERT_EQ(submit(one.get(), p, a), BANET_OK) << banet_last_error();
  EXPECT_EQ(submit(one.get(), p, b), BANET_BUSY);
  EXPECT_NE(std::string(banet_last_error()).find("1 frame is in flight"), std::string::npos);
  EXPECT_EQ(banet_wait(one.get(), nullptr), BANET_OK) << banet_last_error();

  // A caller built against the header before max_frames_in_flight: its struct ends before
  // the field, which then keeps the default (garbage beyond its size is never read).
  banet_options old;
  std::memset(&old, 0x7f, sizeof(old));
  banet_options_init(&old);
  old.struct_size = banet::api::kOptionsSizeWithConfig;
  old.max_frames_in_flight = -5;  // beyond the caller's struct: must be ignored
  ContextPtr older = createContext(&old);
  ASSERT_TRUE(older);
  ASSERT_EQ(submit(older.get(), p, a), BANET_OK) << banet_last_error();
  ASSERT_EQ(submit(older.get(), p, b), BANET_OK) << banet_last_error();  // default 2
  EXPECT_EQ(banet_wait(older.get(), nullptr), BANET_OK);
  EXPECT_EQ(banet_wait(older.get(), nullptr), BANET_OK);
  old.struct_size = banet::api::kOptionsSizeWithConfig + 1;  // neither old nor new
  banet_context* context = nullptr;
  EXPECT_EQ(banet_create(weightsPath().c_str(), &old, &context), BANET_INVALID_ARGUMENT);
}

// banet_destroy with frames in flight waits for them: their outputs are complete after it.
TEST(ApiFrames, DestroyWaitsForFramesInFlight) {
  const Pair p = fixture("64x96").pair;
  Expected want;
  {
    ContextPtr context = createContext();
    ASSERT_TRUE(context);
    want = computeSync(context.get(), p);
  }
  FrameOutputs a(p.width, p.height), b(p.width, p.height);
  banet_context* context = createContext().release();
  ASSERT_NE(context, nullptr);
  ASSERT_EQ(submit(context, p, a), BANET_OK) << banet_last_error();
  ASSERT_EQ(submit(context, p, b), BANET_OK) << banet_last_error();
  banet_destroy(context);
  EXPECT_TRUE(sameBits(a.disparity.dense(), want.disparity));
  EXPECT_TRUE(sameBits(b.disparity.dense(), want.disparity));
}

// A frame of another size behind one in flight: the first keeps its tensors until it is
// done, both results are right, and the sizes can alternate.
TEST(ApiFrames, SizeChangesBetweenFramesInFlight) {
  const Pair small = fixture("64x96").pair, large = fixture("75x209").pair;
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const Expected want_small = computeSync(context.get(), small);
  const Expected want_large = computeSync(context.get(), large);
  for (int round = 0; round < 2; ++round) {
    FrameOutputs s(small.width, small.height), l(large.width, large.height);
    ASSERT_EQ(submit(context.get(), small, s), BANET_OK) << banet_last_error();
    ASSERT_EQ(submit(context.get(), large, l), BANET_OK) << banet_last_error();
    ASSERT_EQ(banet_wait(context.get(), nullptr), BANET_OK) << banet_last_error();
    ASSERT_EQ(banet_wait(context.get(), nullptr), BANET_OK) << banet_last_error();
    EXPECT_TRUE(sameBits(s.disparity.dense(), want_small.disparity)) << "round " << round;
    EXPECT_TRUE(sameBits(l.disparity.dense(), want_large.disparity)) << "round " << round;
    EXPECT_TRUE(sameBits(l.confidence.dense(), want_large.confidence)) << "round " << round;
  }
}

// The frame's latency is reported like banet_compute's time.
TEST(ApiFrames, WaitRecordsTheFramesLatency) {
  const Pair p = fixture("64x96").pair;
  banet_options options;
  banet_options_init(&options);
  options.profiling = 1;
  ContextPtr context = createContext(&options);
  ASSERT_TRUE(context);
  FrameOutputs out(p.width, p.height);
  ASSERT_EQ(submit(context.get(), p, out), BANET_OK) << banet_last_error();
  ASSERT_EQ(banet_wait(context.get(), nullptr), BANET_OK) << banet_last_error();
  banet_timings t{};
  t.struct_size = sizeof(t);
  ASSERT_EQ(banet_get_timings(context.get(), &t), BANET_OK);
  EXPECT_GT(t.total_ms, 0.0);
  double stages = 0;
  for (double ms : t.stage_ms) stages += ms;
  EXPECT_GT(stages, 0.0);  // the frame's launches, profiled
}

}  // namespace
}  // namespace banet_api_test
