// Threads and the C API: a context used by one thread answers BANET_BUSY at once to every
// other thread and changes nothing; separate contexts run in parallel and agree bit for
// bit; the last error is per thread.
#include <gtest/gtest.h>

#include <cstring>
#include <future>
#include <thread>

#include "banet/banet.h"
#include "host/api/test_hooks.h"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

// Deterministic: the compute hook holds the first call inside banet_compute (the context
// taken) until the main thread has made its calls, so they cannot miss the busy window;
// if a call waited instead of answering BUSY, this test would hang.
TEST(ApiThreads, ContextInUseAnswersBusyAndChangesNothing) {
  const Pair& p = fixture("64x96").pair;
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const std::vector<float> expected = disparity(context.get(), p);

  std::promise<void> entered, release;
  std::shared_future<void> released = release.get_future().share();
  banet::api::test::setComputeHook(context.get(), [&entered, released] {
    entered.set_value();
    released.wait();
  });
  Plane held(p.width, p.height);
  banet_status held_status = BANET_INTERNAL;
  std::string held_error = "unset";
  std::thread holder([&] {
    banet_outputs outputs;
    banet_outputs_init(&outputs);
    outputs.disparity = held.plane();
    const banet_image l = p.leftImage(), r = p.rightImage();
    held_status = banet_compute(context.get(), &l, &r, &outputs);
    held_error = banet_last_error();
  });
  entered.get_future().wait();

  Plane other(p.width, p.height);
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = other.plane();
  const banet_image l = p.leftImage(), r = p.rightImage();
  EXPECT_EQ(banet_compute(context.get(), &l, &r, &outputs), BANET_BUSY);
  EXPECT_NE(std::strstr(banet_last_error(), "in use by another thread"), nullptr)
      << banet_last_error();
  banet_timings timings{};
  timings.struct_size = sizeof(timings);
  timings.total_ms = -1;
  EXPECT_EQ(banet_get_timings(context.get(), &timings), BANET_BUSY);
  EXPECT_EQ(timings.total_ms, -1);
  banet_device_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_device_info(context.get(), &info), BANET_BUSY);
  EXPECT_EQ(info.name[0], '\0');
  EXPECT_TRUE(other.dense() == Plane(p.width, p.height).dense()) << "a BUSY call wrote";

  release.set_value();
  holder.join();
  banet::api::test::setComputeHook(context.get(), {});
  EXPECT_EQ(held_status, BANET_OK) << held_error;
  EXPECT_EQ(held_error, "");  // the main thread's BUSY messages are not the holder's
  EXPECT_EQ(std::memcmp(held.dense().data(), expected.data(), expected.size() * 4), 0);
  // Free again.
  EXPECT_EQ(banet_get_timings(context.get(), &timings), BANET_OK) << banet_last_error();
  EXPECT_GT(timings.total_ms, 0);
}

// Two contexts, each created and used on its own thread at the same time, give the same
// bits as each other and as a run on the main thread.
TEST(ApiThreads, TwoContextsInParallelGiveIdenticalResults) {
  const Pair& small = fixture("64x96").pair;
  const Pair& padded = fixture("75x209").pair;
  std::promise<void> go;
  std::shared_future<void> start = go.get_future().share();
  auto work = [&] {
    start.wait();
    ContextPtr context = createContext();
    std::vector<std::vector<float>> out;
    if (!context) return out;
    for (const Pair* pair : {&small, &padded, &small})
      out.push_back(disparity(context.get(), *pair));
    return out;
  };
  auto a = std::async(std::launch::async, work);
  auto b = std::async(std::launch::async, work);
  go.set_value();
  const auto ra = a.get(), rb = b.get();
  ASSERT_EQ(ra.size(), 3u);
  ASSERT_EQ(rb.size(), 3u);
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const std::vector<float> alone = disparity(context.get(), padded);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(ra[i] == rb[i]) << "pass " << i;
  EXPECT_TRUE(ra[1] == alone);
  EXPECT_TRUE(ra[0] == ra[2]);
}

}  // namespace
}  // namespace banet_api_test
