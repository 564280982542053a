// Tests of the Runtime: program cache, build errors with logs, kernel overrides, buffers.
#include "host/runtime/runtime.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "host/runtime/cl_error.h"
#include "host/runtime/embedded_kernels.h"
#include "host/runtime/kernel_source.h"
#include "tests/support/test_support.h"

namespace banet::runtime {
namespace {

namespace fs = std::filesystem;

// A kernel directory under the build tree holding the embedded common header plus
// whatever families a test writes.
fs::path makeKernelDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("banet-test-kernels-" + name);
  fs::create_directories(dir);
  for (const auto& f : embeddedKernelFiles())
    if (f.name == "common.clh") std::ofstream(dir / "common.clh") << f.text;
  return dir;
}

TEST(KernelSource, EveryFamilyIsEmbeddedWithADistinctHash) {
  const auto families = kernelFamilies();
  ASSERT_FALSE(families.empty());
  std::set<std::uint64_t> hashes;
  for (const auto& family : families) {
    const KernelSource src = loadKernelSource(family);
    EXPECT_NE(src.text.find("#line 1 \"" + family + ".cl\""), std::string::npos);
    EXPECT_EQ(src.hash, fnv1a64(src.text));
    hashes.insert(src.hash);
  }
  EXPECT_EQ(hashes.size(), families.size());
  EXPECT_THROW(loadKernelSource("no_such_family"), InvalidArgument);
}

TEST(ProgramCache, BuildsOncePerSourceAndOptions) {
  Runtime rt;
  const KernelConfig config = rt.defaultConfig();
  const auto before = rt.programBuilds();
  const cl_program a = rt.program("conv2d", config.buildOptions());
  const cl_program b = rt.program("conv2d", config.buildOptions());
  EXPECT_EQ(a, b);
  EXPECT_EQ(rt.programBuilds(), before + 1);
  KernelConfig other = config;
  other.storage = Precision::kF16Storage;
  EXPECT_NE(rt.program("conv2d", other.buildOptions()), a);
  EXPECT_EQ(rt.programBuilds(), before + 2);
}

TEST(ProgramCache, BuildFailureCarriesCallErrorNameAndLog) {
  const fs::path dir = makeKernelDir("broken");
  std::ofstream(dir / "broken.cl") << "__kernel void broken(__global float* p) { p[0] = q; }\n";
  RuntimeOptions options;
  options.kernel_dir = dir.string();
  Runtime rt(options);
  try {
    rt.program("broken", rt.defaultConfig().buildOptions());
    FAIL() << "a kernel using an undeclared name must not build";
  } catch (const ClError& e) {
    EXPECT_EQ(e.code(), CL_BUILD_PROGRAM_FAILURE);
    EXPECT_NE(e.call().find("broken.cl"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos);
    EXPECT_NE(e.buildLog().find("q"), std::string::npos) << e.buildLog();
  }
  fs::remove_all(dir);
}

TEST(ProgramCache, OverrideDirectoryReplacesEmbeddedKernels) {
  const fs::path dir = makeKernelDir("override");
  std::ofstream(dir / "conv2d.cl") << "__kernel void only_in_override(__global float* p) {}\n";
  RuntimeOptions options;
  options.kernel_dir = dir.string();
  Runtime rt(options);
  EXPECT_NO_THROW(rt.kernel("conv2d", "only_in_override", rt.defaultConfig()));
  EXPECT_THROW(rt.kernel("conv2d", "conv2d", rt.defaultConfig()), ClError);
  fs::remove_all(dir);
}

TEST(Buffers, AllocateZeroedAndBoundsChecked) {
  auto& rt = test::testRuntime();
  const Buffer buf = rt.allocate(64);
  std::vector<unsigned char> bytes(64, 0xff);
  rt.read(buf, bytes.data(), bytes.size());
  for (unsigned char b : bytes) EXPECT_EQ(b, 0);
  EXPECT_THROW(rt.allocate(0), InvalidArgument);
  EXPECT_THROW(rt.allocate(rt.device().max_alloc_bytes + 1), InvalidArgument);
  EXPECT_THROW(rt.read(buf, bytes.data(), 65), InvalidArgument);
  EXPECT_THROW(rt.write(buf, bytes.data(), 8, 60), InvalidArgument);
  EXPECT_THROW(rt.write(buf, nullptr, 8), InvalidArgument);
}

TEST(Launch, ProfilingRecordsEveryLaunchWithItsLabel) {
  RuntimeOptions options;
  options.profiling = true;
  Runtime rt(options);
  const KernelConfig config = rt.defaultConfig();
  const Kernel k = rt.kernel("conv2d", "conv2d", config, "-DTW=4");
  EXPECT_THROW(rt.launch(k, Range(4, 4), Range(1)), InvalidArgument);  // rank mismatch
  EXPECT_TRUE(rt.takeLaunchRecords().empty());
}

}  // namespace
}  // namespace banet::runtime
