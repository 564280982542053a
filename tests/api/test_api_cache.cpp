// The kernel cache of banet_options.cache_dir and banet_get_cache_info (host/runtime/
// binary_cache.cpp does the work; tests/runtime/test_binary_cache.cpp tests the file format).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "banet/banet.hpp"
#include "tests/api/api_test_support.h"
#include "tests/support/temp_dir.h"

namespace banet_api_test {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = banet::test::processTempDir("banet-api-cache-" + name);
  fs::remove_all(dir);
  return dir;
}

banet_cache_info cacheInfo(banet_context* context) {
  banet_cache_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_cache_info(context, &info), BANET_OK) << banet_last_error();
  return info;
}

ContextPtr createWithCache(const std::string& dir, double* ms = nullptr) {
  banet_options options;
  banet_options_init(&options);
  options.cache_dir = dir.c_str();
  const auto start = std::chrono::steady_clock::now();
  ContextPtr context = createContext(&options);
  if (ms != nullptr)
    *ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return context;
}

TEST(ApiCache, TheSecondCreateCompilesNothingAndComputesTheSame) {
  const fs::path dir = freshDir("second");
  const banet::test::RemoveOnExit cleanup(dir);
  const Pair& p = fixture("64x96").pair;
  double first_ms = 0, second_ms = 0;
  ContextPtr first = createWithCache(dir.string(), &first_ms);
  ASSERT_TRUE(first);
  const banet_cache_info cold = cacheInfo(first.get());
  EXPECT_EQ(cold.enabled, 1);
  EXPECT_GT(cold.programs_compiled, 0);
  EXPECT_EQ(cold.programs_loaded, 0);
  EXPECT_EQ(cold.files_written, cold.programs_compiled) << cold.last_problem;
  EXPECT_EQ(cold.files_rejected, 0);
  EXPECT_STREQ(cold.last_problem, "");

  ContextPtr second = createWithCache(dir.string(), &second_ms);
  ASSERT_TRUE(second);
  const banet_cache_info warm = cacheInfo(second.get());
  EXPECT_EQ(warm.programs_loaded, cold.programs_compiled) << warm.last_problem;
  EXPECT_EQ(warm.programs_compiled, 0);
  EXPECT_EQ(warm.files_written, 0);
  // Reported, not asserted: with PoCL's own cache warm both are mostly model upload.
  std::cout << "[api] banet_create with an empty cache " << first_ms << " ms, with a full one "
            << second_ms << " ms (" << cold.programs_compiled << " programs)\n";

  ContextPtr uncached = createContext();
  ASSERT_TRUE(uncached);
  const std::vector<float> want = disparity(uncached.get(), p);
  EXPECT_EQ(disparity(first.get(), p), want);
  EXPECT_EQ(disparity(second.get(), p), want);
}

TEST(ApiCache, NoCacheDirWritesNothing) {
  for (const char* dir : {static_cast<const char*>(nullptr), ""}) {
    banet_options options;
    banet_options_init(&options);
    options.cache_dir = dir;
    ContextPtr context = createContext(&options);
    ASSERT_TRUE(context);
    const banet_cache_info info = cacheInfo(context.get());
    EXPECT_EQ(info.enabled, 0);
    EXPECT_GT(info.programs_compiled, 0);
    EXPECT_EQ(info.programs_loaded + info.files_written + info.files_rejected, 0);
  }
}

// A cache is an optimisation: one that cannot be used costs time, never the context.
TEST(ApiCache, AnUnusableCacheDirIsReportedNotFatal) {
  const fs::path blocker = freshDir("blocked");
  const banet::test::RemoveOnExit cleanup(blocker);
  std::ofstream(blocker.string()) << "a file, not a directory";
  ContextPtr context = createWithCache((blocker / "kernels").string());
  ASSERT_TRUE(context) << banet_last_error();
  const banet_cache_info info = cacheInfo(context.get());
  EXPECT_EQ(info.enabled, 1);
  EXPECT_EQ(info.files_written, 0);
  EXPECT_NE(std::strstr(info.last_problem, "cannot be created"), nullptr) << info.last_problem;
  EXPECT_FALSE(disparity(context.get(), fixture("64x96").pair).empty());
  fs::remove(blocker);
}

TEST(ApiCache, BadArguments) {
  banet_cache_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_cache_info(nullptr, &info), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(banet_last_error(), "context is NULL"), nullptr) << banet_last_error();
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  EXPECT_EQ(banet_get_cache_info(context.get(), nullptr), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(banet_last_error(), "info is NULL"), nullptr) << banet_last_error();
  info.struct_size = 3;
  EXPECT_EQ(banet_get_cache_info(context.get(), &info), BANET_INVALID_ARGUMENT);
}

TEST(ApiCache, CppWrapperReportsTheSame) {
  const fs::path dir = freshDir("cpp");
  const banet::test::RemoveOnExit cleanup(dir);
  banet_options options = banet::defaultOptions();
  const std::string dir_text = dir.string();
  options.cache_dir = dir_text.c_str();
  const banet_cache_info cold = banet::Context::create(weightsPath(), options).cacheInfo();
  const banet_cache_info warm = banet::Context::create(weightsPath(), options).cacheInfo();
  EXPECT_GT(cold.programs_compiled, 0);
  EXPECT_EQ(warm.programs_loaded, cold.programs_compiled);
}

}  // namespace
}  // namespace banet_api_test
