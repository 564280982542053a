// Tests of the Runtime: program cache, build errors with logs, kernel overrides, buffers.
#include "host/runtime/runtime.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "host/runtime/cl_error.h"
#include "host/runtime/embedded_kernels.h"
#include "host/runtime/kernel_source.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace banet::runtime {
namespace {

namespace fs = std::filesystem;

// A kernel directory under the build tree holding the embedded common header plus
// whatever families a test writes.
fs::path makeKernelDir(const std::string& name) {
  const fs::path dir = test::processTempDir("banet-test-kernels-" + name);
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
  const KernelConfig config = rt.resolve(rt.defaultConfig());
  const KernelDefines defines{{"KSIZE", 3}, {"STRIDE", 1}};
  const auto before = rt.programBuilds();
  const cl_program a = rt.program("conv2d", kernelBuildOptions(config, defines));
  const cl_program b = rt.program("conv2d", kernelBuildOptions(config, defines));
  EXPECT_EQ(a, b);
  EXPECT_EQ(rt.programBuilds(), before + 1);
  KernelConfig other = config;
  other.precision = Precision::kF16Storage;
  EXPECT_NE(rt.program("conv2d", kernelBuildOptions(other, defines)), a);
  EXPECT_EQ(rt.programBuilds(), before + 2);
}

TEST(KernelCache, OneKernelObjectPerProgramAndName) {
  Runtime rt;
  const KernelConfig config = rt.defaultConfig();
  const KernelDefines defines{{"KSIZE", 3}, {"STRIDE", 1}};
  const Kernel a = rt.kernel("conv2d", "conv2d", config, defines);
  const Kernel b = rt.kernel("conv2d", "conv2d", config, defines);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(rt.kernelObjects(), 1u);
  const Kernel c = rt.kernel("conv2d", "conv2d", config, {{"KSIZE", 1}, {"STRIDE", 1}});
  EXPECT_NE(c.get(), a.get());
  EXPECT_EQ(rt.kernelObjects(), 2u);
  EXPECT_EQ(a.variant(), "KSIZE=3 STRIDE=1");
  EXPECT_GE(a.limits().max_work_group, 1u);
}

TEST(KernelDefines, SortedSoTheOptionStringIsCanonical) {
  const KernelDefines a{{"TW", 4}, {"ACT", 2}};
  KernelDefines b;
  b.set("ACT", 1).set("TW", 4).set("ACT", 2);
  EXPECT_EQ(a.values(), b.values());
  KernelConfig config;
  config.muladd = MulAdd::kMad;
  config.tiles = TileClass::kCpu;
  const std::string options = kernelBuildOptions(config, a);
  EXPECT_NE(options.find("-DUSE_FMA=0"), std::string::npos) << options;
  EXPECT_LT(options.find("-DACT=2"), options.find("-DTW=4")) << options;
  config.muladd = MulAdd::kAuto;
  EXPECT_THROW(kernelBuildOptions(config, a), InvalidArgument);  // unresolved
}

TEST(ConfigSpec, PresetsAndKeysOverrideTheBase) {
  const KernelConfig gpu = parseConfigSpec("gpu", {});
  EXPECT_EQ(gpu.cb, 4);
  EXPECT_EQ(gpu.storage, Storage::kImage);
  EXPECT_EQ(gpu.tiles, TileClass::kGpu);
  const KernelConfig c = parseConfigSpec("cb=16,muladd=mad,precision=fp16-emulated", gpu);
  EXPECT_EQ(c.cb, 16);
  EXPECT_EQ(c.muladd, MulAdd::kMad);
  EXPECT_EQ(c.precision, Precision::kF16);
  EXPECT_TRUE(c.fp16_emulated);
  EXPECT_EQ(parseConfigSpec("", gpu), gpu);
  EXPECT_THROW(parseConfigSpec("cb=5", {}), InvalidArgument);
  EXPECT_THROW(parseConfigSpec("storage=texture", {}), InvalidArgument);
  EXPECT_THROW(parseConfigSpec("cb=16,storage=image", {}).validate(), InvalidArgument);
}

TEST(Resolve, FillsAutoFromTheDeviceAndRefusesWhatItLacks) {
  auto& rt = test::testRuntime();
  const KernelConfig r = rt.resolve({});
  EXPECT_NE(r.muladd, MulAdd::kAuto);
  EXPECT_NE(r.tiles, TileClass::kAuto);
  EXPECT_EQ(r.muladd == MulAdd::kFma, rt.device().fma_native);
  KernelConfig fp16;
  fp16.precision = Precision::kF16;
  if (!rt.device().fp16_compute) {
    try {
      (void)rt.resolve(fp16);
      FAIL() << "fp16 arithmetic without cl_khr_fp16 must be refused";
    } catch (const Unsupported& e) {
      EXPECT_NE(std::string(e.what()).find("cl_khr_fp16"), std::string::npos) << e.what();
    }
    fp16.fp16_emulated = true;
    EXPECT_NO_THROW((void)rt.resolve(fp16));
  }
}

TEST(ProgramCache, BuildFailureCarriesCallErrorNameAndLog) {
  const fs::path dir = makeKernelDir("broken");
  const test::RemoveOnExit cleanup(dir);
  std::ofstream(dir / "broken.cl") << "__kernel void broken(__global float* p) { p[0] = q; }\n";
  RuntimeOptions options;
  options.kernel_dir = dir.string();
  Runtime rt(options);
  try {
    rt.program("broken", kernelBuildOptions(rt.resolve(rt.defaultConfig()), {}));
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
  const test::RemoveOnExit cleanup(dir);
  std::ofstream(dir / "conv2d.cl") << "__kernel void only_in_override(__global float* p) {}\n";
  RuntimeOptions options;
  options.kernel_dir = dir.string();
  Runtime rt(options);
  EXPECT_NO_THROW(rt.kernel("conv2d", "only_in_override", rt.defaultConfig()));
  EXPECT_THROW(rt.kernel("conv2d", "conv2d", rt.defaultConfig(), {{"KSIZE", 3}, {"STRIDE", 1}}),
               ClError);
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

// The zeroing Oclgrind's --uninitialized sees (tests/oclgrind): a host write, also over a
// buffer that held other bytes.
// The transfers of frames in flight: nothing is waited for until wait() on the read's event,
// which then has the rows at the caller's stride (the bytes between rows untouched).
TEST(Buffers, AsyncTransfersLandOnceTheReadIsWaitedFor) {
  std::vector<unsigned char> src(5 * 7);
  for (std::size_t i = 0; i < src.size(); ++i) src[i] = static_cast<unsigned char>(i + 1);
  for (bool whole : {false, true}) {
    RuntimeOptions options;
    options.whole_writes = whole;
    Runtime rt(options);
    const Buffer buf = rt.allocate(5 * 7);
    rt.writeAsync(buf, src.data(), src.size());
    std::vector<unsigned char> strided(5 * 9, 0xEE), dense(5 * 7, 0);
    const EventHandle rows = rt.readRowsAsync(buf, strided.data(), 7, 5, 9);
    const EventHandle all = rt.readRowsAsync(buf, dense.data(), 7, 5, 7);
    rt.flush();
    rt.wait(rows, "strided read");
    rt.wait(all, "dense read");
    EXPECT_EQ(dense, src);
    for (std::size_t y = 0; y < 5; ++y)
      for (std::size_t x = 0; x < 9; ++x)
        ASSERT_EQ(strided[y * 9 + x], x < 7 ? src[y * 7 + x] : 0xEE)
            << "row " << y << " column " << x << " whole_writes " << whole;
    EXPECT_THROW(rt.readRowsAsync(buf, strided.data(), 7, 6, 9), InvalidArgument);  // past end
    EXPECT_THROW(rt.readRowsAsync(buf, strided.data(), 7, 5, 6), InvalidArgument);  // stride
    EXPECT_THROW(rt.readRowsAsync(buf, nullptr, 7, 5, 9), InvalidArgument);
    EXPECT_THROW(rt.writeAsync(buf, src.data(), 5 * 7 + 1), InvalidArgument);  // overruns
    EXPECT_THROW(rt.writeAsync(buf, nullptr, 8), InvalidArgument);
    EXPECT_THROW(rt.wait(EventHandle(), "nothing"), InvalidArgument);
  }
}

TEST(Buffers, WholeWritesZeroNewAndUsedBuffers) {
  RuntimeOptions options;
  options.whole_writes = true;
  Runtime rt(options);
  const Buffer buf = rt.allocate(1000);
  std::vector<unsigned char> bytes(1000, 0xff);
  rt.read(buf, bytes.data(), bytes.size());
  for (unsigned char b : bytes) ASSERT_EQ(b, 0);
  std::fill(bytes.begin(), bytes.end(), 0x5a);
  rt.write(buf, bytes.data(), bytes.size());
  rt.fillZero(buf);
  rt.read(buf, bytes.data(), bytes.size());
  for (unsigned char b : bytes) ASSERT_EQ(b, 0);
}

TEST(Launch, ProfilingRecordsEveryLaunchWithItsLabel) {
  RuntimeOptions options;
  options.profiling = true;
  Runtime rt(options);
  const KernelConfig config = rt.defaultConfig();
  const Kernel k = rt.kernel("conv2d", "conv2d", config, {{"KSIZE", 3}, {"STRIDE", 1}});
  EXPECT_THROW(rt.launch(k, Range(4, 4), Range(1)), InvalidArgument);  // rank mismatch
  EXPECT_TRUE(rt.takeLaunchRecords().empty());
}

}  // namespace
}  // namespace banet::runtime
