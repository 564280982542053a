// Tests of the on-disk program binary cache: host/runtime/binary_cache.{h,cpp} (the file
// format), host/runtime/program_build.cpp and Runtime::program (loading, rejecting and
// replacing cached binaries).
#include "host/runtime/binary_cache.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "host/ops/elementwise.h"
#include "host/runtime/runtime.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace banet::runtime {
namespace {

namespace fs = std::filesystem;

// A fresh, empty directory per test under the system temp dir.
fs::path freshDir(const std::string& name) {
  const fs::path dir = test::processTempDir("banet-test-binary-cache-" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<unsigned char> fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

const std::vector<unsigned char> kBinary = {1, 2, 3, 250, 0, 7};

TEST(BinaryCacheFile, StoreThenLoadReturnsTheBytes) {
  const fs::path dir = freshDir("roundtrip");
  const test::RemoveOnExit cleanup(dir);
  const BinaryCache cache(dir.string());  // created by the store
  std::string problem;
  ASSERT_TRUE(cache.store("key one", kBinary, problem)) << problem;
  const auto loaded = cache.load("key one", problem);
  ASSERT_TRUE(loaded.has_value()) << problem;
  EXPECT_EQ(*loaded, kBinary);
  EXPECT_TRUE(problem.empty());
  // Only the final file remains: the temporary was renamed.
  EXPECT_EQ(std::distance(fs::directory_iterator(cache.dir()), fs::directory_iterator()), 1);
}

TEST(BinaryCacheFile, AMissingFileIsAPlainMiss) {
  const fs::path dir = freshDir("miss");
  const test::RemoveOnExit cleanup(dir);
  const BinaryCache cache(dir.string());
  std::string problem;
  EXPECT_FALSE(cache.load("absent", problem).has_value());
  EXPECT_TRUE(problem.empty());
}

TEST(BinaryCacheFile, DisabledCacheNeitherLoadsNorStores) {
  const BinaryCache cache("");
  std::string problem;
  EXPECT_FALSE(cache.enabled());
  EXPECT_FALSE(cache.store("k", kBinary, problem));
  EXPECT_FALSE(cache.load("k", problem).has_value());
  EXPECT_TRUE(problem.empty());
}

// Each damage a file can suffer is rejected with a reason, never loaded.
TEST(BinaryCacheFile, DamagedFilesAreRejectedWithAReason) {
  const fs::path dir = freshDir("damaged");
  const test::RemoveOnExit cleanup(dir);
  const BinaryCache cache(dir.string());
  std::string problem;
  ASSERT_TRUE(cache.store("k", kBinary, problem)) << problem;
  const fs::path path = cache.pathFor("k");
  const std::vector<unsigned char> good = fileBytes(path);

  struct Damage {
    const char* name;
    std::vector<unsigned char> bytes;
    const char* reason;
  };
  std::vector<unsigned char> flipped = good;
  flipped[good.size() - 9] ^= 0x40;  // the binary's last byte (the checksum follows it)
  std::vector<unsigned char> other_magic = good;
  other_magic[0] = 'X';
  const Damage damages[] = {
      {"truncated", {good.begin(), good.end() - 3}, "truncated binary"},
      {"bit flip", flipped, "checksum mismatch"},
      {"not ours", other_magic, "not a BANet-CL program binary"},
      {"empty", {}, "not a BANet-CL program binary"},
  };
  for (const Damage& d : damages) {
    writeBytes(path, d.bytes);
    problem.clear();
    EXPECT_FALSE(cache.load("k", problem).has_value()) << d.name;
    EXPECT_NE(problem.find(d.reason), std::string::npos) << d.name << ": " << problem;
    EXPECT_NE(problem.find(path.string()), std::string::npos) << d.name << ": " << problem;
  }
}

long peakRssKib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// A corrupt length field is rejected before anything of its size is allocated: the reader
// used to allocate and zero the 2 GiB that a file of 35 bytes claimed (found by
// fuzz_binary_cache).
TEST(BinaryCacheFile, ALengthPastTheEndIsRejectedWithoutAllocatingIt) {
  const fs::path dir = freshDir("length");
  const test::RemoveOnExit cleanup(dir);
  const BinaryCache cache(dir.string());
  std::string problem;
  ASSERT_TRUE(cache.store("k", kBinary, problem)) << problem;
  const fs::path path = cache.pathFor("k");
  std::vector<unsigned char> bytes = fileBytes(path);
  // The u64 binary size follows the magic (8 bytes), the u32 key length and the key "k".
  const std::uint64_t claimed = std::uint64_t{1} << 31;
  std::memcpy(bytes.data() + 8 + 4 + 1, &claimed, sizeof(claimed));
  writeBytes(path, bytes);
  const long peak_before = peakRssKib();
  EXPECT_FALSE(cache.load("k", problem).has_value());
  EXPECT_NE(problem.find("truncated binary"), std::string::npos) << problem;
  EXPECT_LT(peakRssKib() - peak_before, 512L * 1024) << "the claimed 2 GiB was allocated";

  // The same for the key length (at most 1 MiB).
  const std::uint32_t key_claimed = 1u << 20;
  std::memcpy(bytes.data() + 8, &key_claimed, sizeof(key_claimed));
  writeBytes(path, bytes);
  EXPECT_FALSE(cache.load("k", problem).has_value());
  EXPECT_NE(problem.find("truncated key"), std::string::npos) << problem;
}

TEST(BinaryCacheFile, AFileOfAnotherKeyIsRejected) {
  const fs::path dir = freshDir("other-key");
  const test::RemoveOnExit cleanup(dir);
  const BinaryCache cache(dir.string());
  std::string problem;
  ASSERT_TRUE(cache.store("driver 1.0", kBinary, problem)) << problem;
  // Same file name, other key text: what a hash collision would look like.
  fs::rename(cache.pathFor("driver 1.0"), cache.pathFor("driver 2.0"));
  EXPECT_FALSE(cache.load("driver 2.0", problem).has_value());
  EXPECT_NE(problem.find("made for another"), std::string::npos) << problem;
}

TEST(BinaryCacheFile, AnUnwritableDirectoryIsReportedNotThrown) {
  const fs::path blocker = freshDir("blocked");
  const test::RemoveOnExit cleanup(blocker);
  std::ofstream(blocker.string()) << "a file where the directory should be";
  const BinaryCache cache((blocker / "sub").string());
  std::string problem;
  EXPECT_FALSE(cache.store("k", kBinary, problem));
  EXPECT_NE(problem.find("cannot be created"), std::string::npos) << problem;
  fs::remove(blocker);
}

TEST(BinaryCacheKey, ChangesWithEverythingThatChangesTheBinary) {
  DeviceInfo device;
  device.platform_name = "Portable Computing Language";
  device.name = "cpu";
  device.driver_version = "3.1";
  const std::string base = binaryCacheKey(device, "conv2d", 42, "-DCB=16");
  DeviceInfo new_driver = device;
  new_driver.driver_version = "3.2";
  DeviceInfo other_device = device;
  other_device.name = "Adreno 740";
  EXPECT_NE(binaryCacheKey(new_driver, "conv2d", 42, "-DCB=16"), base);
  EXPECT_NE(binaryCacheKey(other_device, "conv2d", 42, "-DCB=16"), base);
  EXPECT_NE(binaryCacheKey(device, "conv2d", 43, "-DCB=16"), base);
  EXPECT_NE(binaryCacheKey(device, "conv2d", 42, "-DCB=4"), base);
  EXPECT_NE(binaryCacheKey(device, "depthwise_conv", 42, "-DCB=16"), base);
  EXPECT_EQ(binaryCacheKey(device, "conv2d", 42, "-DCB=16"), base);
  EXPECT_NE(BinaryCache("d").pathFor(base), BinaryCache("d").pathFor(base + " "));
}

// An op whose kernel comes from the cache computes what a source-built one does.
std::vector<float> addWithFreshRuntime(const fs::path& cache_dir, BinaryCacheStats& stats,
                                       std::size_t& source_builds) {
  RuntimeOptions options;
  options.cache_dir = cache_dir.string();
  Runtime rt(options);
  const KernelConfig config = rt.defaultConfig();
  ops::Elementwise add(rt, {ops::ElementwiseKind::kAdd, ops::Activation::kRelu}, config);
  const Shape shape{5, 3, 7};
  const DeviceTensor a = test::makeTensor(rt, shape, config, test::randomValues(105, 1, -2, 2));
  const DeviceTensor b = test::makeTensor(rt, shape, config, test::randomValues(105, 2, -2, 2));
  DeviceTensor out(rt, shape, config);
  add.enqueue(a, b, out);
  stats = rt.binaryCacheStats();
  source_builds = rt.programBuilds();
  return download(rt, out);
}

TEST(RuntimeBinaryCache, SecondRuntimeLoadsWhatTheFirstCompiled) {
  const fs::path dir = freshDir("runtime");
  const test::RemoveOnExit cleanup(dir);
  BinaryCacheStats first, second;
  std::size_t first_builds = 0, second_builds = 0;
  const auto compiled = addWithFreshRuntime(dir, first, first_builds);
  EXPECT_EQ(first_builds, 1u);
  EXPECT_EQ(first.stored, 1u) << first.last_problem;
  EXPECT_EQ(first.loaded, 0u);
  const auto cached = addWithFreshRuntime(dir, second, second_builds);
  EXPECT_EQ(second_builds, 0u) << second.last_problem;
  EXPECT_EQ(second.loaded, 1u);
  EXPECT_EQ(second.rejected, 0u);
  EXPECT_EQ(cached, compiled);  // the same device code: bit-identical
}

TEST(RuntimeBinaryCache, ADamagedFileIsRebuiltAndReplaced) {
  const fs::path dir = freshDir("runtime-damaged");
  const test::RemoveOnExit cleanup(dir);
  BinaryCacheStats stats;
  std::size_t builds = 0;
  const auto compiled = addWithFreshRuntime(dir, stats, builds);
  ASSERT_EQ(stats.stored, 1u) << stats.last_problem;
  const fs::path file = fs::directory_iterator(dir)->path();
  std::vector<unsigned char> bytes = fileBytes(file);
  bytes.resize(bytes.size() / 2);
  writeBytes(file, bytes);

  EXPECT_EQ(addWithFreshRuntime(dir, stats, builds), compiled);
  EXPECT_EQ(builds, 1u);
  EXPECT_EQ(stats.rejected, 1u);
  EXPECT_EQ(stats.stored, 1u);
  EXPECT_NE(stats.last_problem.find("truncated"), std::string::npos) << stats.last_problem;
  // The replacement is whole again: the next runtime loads it.
  EXPECT_EQ(addWithFreshRuntime(dir, stats, builds), compiled);
  EXPECT_EQ(builds, 0u);
  EXPECT_EQ(stats.loaded, 1u);
}

// A binary the driver refuses (valid file, garbage device code) is rebuilt from source.
TEST(RuntimeBinaryCache, ABinaryTheDriverRefusesIsRebuilt) {
  const fs::path dir = freshDir("runtime-refused");
  const test::RemoveOnExit cleanup(dir);
  BinaryCacheStats stats;
  std::size_t builds = 0;
  const auto compiled = addWithFreshRuntime(dir, stats, builds);
  const fs::path file = fs::directory_iterator(dir)->path();
  // Rewrite the file through the cache itself, so only the device code is wrong.
  std::ifstream in(file, std::ios::binary);
  char magic[8];
  std::uint32_t key_size = 0;
  in.read(magic, 8);
  in.read(reinterpret_cast<char*>(&key_size), sizeof(key_size));
  std::string key(key_size, '\0');
  in.read(key.data(), key_size);
  in.close();
  std::string problem;
  ASSERT_TRUE(BinaryCache(dir.string()).store(key, std::vector<unsigned char>(4096, 0xAB), problem))
      << problem;

  EXPECT_EQ(addWithFreshRuntime(dir, stats, builds), compiled);
  EXPECT_EQ(builds, 1u);
  EXPECT_EQ(stats.rejected, 1u);
  EXPECT_NE(stats.last_problem.find("rejected: clCreateProgramWithBinary"), std::string::npos)
      << stats.last_problem;
}

TEST(RuntimeBinaryCache, AnUnusableDirectoryStillBuildsAndSaysWhy) {
  const fs::path blocker = freshDir("runtime-blocked");
  const test::RemoveOnExit cleanup(blocker);
  std::ofstream(blocker.string()) << "not a directory";
  BinaryCacheStats stats;
  std::size_t builds = 0;
  const fs::path inside = blocker / "cache";
  EXPECT_FALSE(addWithFreshRuntime(inside, stats, builds).empty());
  EXPECT_EQ(builds, 1u);
  EXPECT_EQ(stats.stored, 0u);
  EXPECT_NE(stats.last_problem.find("cannot be created"), std::string::npos) << stats.last_problem;
  fs::remove(blocker);
}

}  // namespace
}  // namespace banet::runtime
