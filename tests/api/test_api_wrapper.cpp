// The header-only C++ wrapper (include/banet/banet.hpp): RAII contexts, results as vectors,
// failures as banet::Exception carrying the status and banet_last_error()'s message.
#include <gtest/gtest.h>

#include <cstring>

#include "banet/banet.hpp"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

TEST(ApiCpp, ContextComputesAndReports) {
  const Pair& p = fixture("64x96").pair;
  banet_options options = banet::defaultOptions();
  options.profiling = 1;
  banet::Context context = banet::Context::create(weightsPath(), options);
  const banet::Result r = context.compute(p.leftImage(), p.rightImage(), true, true);
  EXPECT_EQ(r.width, p.width);
  EXPECT_EQ(r.height, p.height);
  const std::size_t n = static_cast<std::size_t>(p.width) * p.height;
  ASSERT_EQ(r.disparity.size(), n);
  ASSERT_EQ(r.confidence.size(), n);
  ASSERT_EQ(r.attention.size(), n);

  ContextPtr c_context = createContext();
  ASSERT_TRUE(c_context);
  const std::vector<float> want = disparity(c_context.get(), p);
  EXPECT_EQ(std::memcmp(r.disparity.data(), want.data(), n * sizeof(float)), 0);
  EXPECT_TRUE(context.compute(p.leftImage(), p.rightImage()).confidence.empty());

  EXPECT_GT(context.timings().stage_ms[BANET_STAGE_FEATURES], 0.0);
  EXPECT_GT(std::strlen(context.deviceInfo().name), 0u);

  banet::Context moved = std::move(context);
  EXPECT_FALSE(context);  // NOLINT(bugprone-use-after-move): moved-from is empty
  EXPECT_TRUE(moved);
  const std::vector<unsigned char> bytes = readBytes(weightsPath());
  moved = banet::Context::createFromMemory(bytes.data(), bytes.size());
  EXPECT_EQ(moved.compute(p.leftImage(), p.rightImage()).disparity, want);
  banet_context* raw = moved.release();
  EXPECT_FALSE(moved);
  banet_destroy(raw);
}

TEST(ApiCpp, FailuresThrowWithStatusAndMessage) {
  try {
    banet::Context::create(weightsPath() + ".absent");
    FAIL() << "a missing model loaded";
  } catch (const banet::Exception& e) {
    EXPECT_EQ(e.status(), BANET_MODEL_FILE);
    EXPECT_NE(std::string(e.what()).find("BANET_MODEL_FILE: banet_create: cannot open"),
              std::string::npos)
        << e.what();
  }
  banet::Context empty(nullptr);
  const Pair& p = fixture("64x96").pair;
  try {
    empty.compute(p.leftImage(), p.rightImage());
    FAIL() << "an empty context computed";
  } catch (const banet::Exception& e) {
    EXPECT_EQ(e.status(), BANET_INVALID_ARGUMENT);
  }
  EXPECT_THROW(empty.timings(), banet::Exception);
  EXPECT_NO_THROW(banet::check(BANET_OK));
}

}  // namespace
}  // namespace banet_api_test
