// The kernel configuration through the C API: banet_options' precision, channel block,
// storage, multiply-add, tile class and config spec; what banet_get_config_info reports;
// the refusal of fp16 arithmetic on a device without cl_khr_fp16; bad values and conflicts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "banet/banet.h"
#include "banet/banet.hpp"
#include "tests/api/api_test_support.h"
#include "tests/support/scoped_env.h"

namespace banet_api_test {
namespace {

banet_config_info configOf(const banet_context* context) {
  banet_config_info info;
  std::memset(&info, 0x5A, sizeof(info));
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_config_info(context, &info), BANET_OK) << banet_last_error();
  return info;
}

banet_device_info deviceOf(const banet_context* context) {
  banet_device_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_device_info(context, &info), BANET_OK) << banet_last_error();
  return info;
}

// "fp32 image cb4 mad gpu" for failure messages.
std::string describe(const banet_config_info& c) {
  return std::string(banet_precision_name(c.precision)) + (c.fp16_emulated ? "(emulated)" : "") +
         " " + banet_storage_name(c.storage) + " cb" + std::to_string(c.channel_block) + " " +
         banet_muladd_name(c.muladd) + " " + banet_tiles_name(c.tiles) + " [" + c.name + "]";
}

// `got` is `want`, *context stayed NULL, and the last error mentions `needle`.
::testing::AssertionResult createFails(const banet_options& options, banet_status want,
                                       const std::string& needle) {
  static int dummy;
  banet_context* context = reinterpret_cast<banet_context*>(&dummy);
  const banet_status got = banet_create(weightsPath().c_str(), &options, &context);
  const std::string message = banet_last_error();
  if (got == BANET_OK) banet_destroy(context);
  if (got != want)
    return ::testing::AssertionFailure() << banet_status_name(got) << " instead of "
                                         << banet_status_name(want) << " (" << message << ")";
  if (context != nullptr) return ::testing::AssertionFailure() << "*context is not NULL";
  if (message.find(needle) == std::string::npos)
    return ::testing::AssertionFailure()
           << "last error '" << message << "' lacks '" << needle << "'";
  return ::testing::AssertionSuccess();
}

banet_options defaults() {
  banet_options o;
  banet_options_init(&o);
  return o;
}

using banet::test::ScopedEnv;

TEST(ApiConfig, InitFillsAutoAndTheInfoReportsAResolvedConfig) {
  const banet_options o = defaults();
  EXPECT_EQ(o.channel_block, 0);
  EXPECT_EQ(o.storage, BANET_STORAGE_AUTO);
  EXPECT_EQ(o.muladd, BANET_MULADD_AUTO);
  EXPECT_EQ(o.tiles, BANET_TILES_AUTO);
  EXPECT_EQ(o.config, nullptr);

  const ScopedEnv no_override("BANET_CONFIG", "");
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const banet_config_info c = configOf(context.get());
  const banet_device_info d = deviceOf(context.get());
  std::cout << "[api] auto config on " << d.name << ": " << describe(c) << "\n";
  EXPECT_EQ(c.precision, BANET_PRECISION_FP32);
  EXPECT_EQ(c.fp16_emulated, 0);
  // Resolved: no auto left, and a combination kernels exist for.
  EXPECT_TRUE(c.storage == BANET_STORAGE_BUFFER || c.storage == BANET_STORAGE_IMAGE);
  EXPECT_TRUE(c.channel_block == 4 || c.channel_block == 8 || c.channel_block == 16);
  EXPECT_TRUE(c.muladd == BANET_MULADD_FMA || c.muladd == BANET_MULADD_MAD);
  EXPECT_TRUE(c.tiles == BANET_TILES_CPU || c.tiles == BANET_TILES_GPU);
  if (c.storage == BANET_STORAGE_IMAGE) {
    EXPECT_EQ(c.channel_block, 4);
  }
  // docs/performance.md: GPU-class devices get CB 4 and GPU tiles, CPUs CB 16 buffers.
  if (c.tiles == BANET_TILES_CPU) {
    EXPECT_EQ(c.channel_block, 16);
    EXPECT_EQ(c.storage, BANET_STORAGE_BUFFER);
  }
  EXPECT_EQ(std::string(c.name).rfind("f32_cb" + std::to_string(c.channel_block), 0), 0u) << c.name;
  // The C++ wrapper reports the same.
  banet::Context cpp = banet::Context::create(weightsPath());
  EXPECT_STREQ(cpp.configInfo().name, c.name);
}

// Every field applied: images with an auto channel block (4), mad, GPU tiles. The disparity
// stays within the golden fixture's fp32 bound; an explicit channel block 4 is the same.
TEST(ApiConfig, ExplicitFieldsAreUsedAndComputeCorrectly) {
  banet_options o = defaults();
  o.storage = BANET_STORAGE_IMAGE;
  o.muladd = BANET_MULADD_MAD;
  o.tiles = BANET_TILES_GPU;
  ContextPtr context = createContext(&o);
  ASSERT_TRUE(context);
  const banet_config_info c = configOf(context.get());
  EXPECT_EQ(c.precision, BANET_PRECISION_FP32) << describe(c);
  EXPECT_EQ(c.storage, BANET_STORAGE_IMAGE) << describe(c);
  EXPECT_EQ(c.channel_block, 4) << describe(c);
  EXPECT_EQ(c.muladd, BANET_MULADD_MAD) << describe(c);
  EXPECT_EQ(c.tiles, BANET_TILES_GPU) << describe(c);
  EXPECT_STREQ(c.name, "f32_cb4_img_mad_gpu");

  const Fixture& f = fixture("64x96");
  const std::vector<float> disp = disparity(context.get(), f.pair);
  const std::vector<float> want = f.file.floats("disp");
  ASSERT_EQ(disp.size(), want.size());
  double max_abs = 0;
  for (std::size_t i = 0; i < disp.size(); ++i) {
    const double e = std::fabs(static_cast<double>(disp[i]) - want[i]);
    max_abs = std::max(max_abs, std::isnan(e) ? INFINITY : e);
  }
  std::cout << "[api] 64x96 " << c.name << " vs PyTorch float32: max abs " << max_abs << " px\n";
  EXPECT_LE(max_abs, 1e-3);

  o.channel_block = 4;
  ContextPtr explicit_cb = createContext(&o);
  ASSERT_TRUE(explicit_cb);
  EXPECT_STREQ(configOf(explicit_cb.get()).name, "f32_cb4_img_mad_gpu");
}

// The layers in order: the device's auto choice, env BANET_CONFIG, the fields, the spec.
// BANET_CONFIG=gpu gives images with CB 4 and GPU tiles; an explicit channel block 8 with
// auto storage turns them into buffers; the spec's precision overrides the field's.
TEST(ApiConfig, EnvThenFieldsThenSpec) {
  const ScopedEnv env("BANET_CONFIG", "gpu,muladd=fma");
  banet_options o = defaults();
  o.channel_block = 8;
  o.precision = BANET_PRECISION_FP32;
  o.config = "precision=fp16-emulated";
  ContextPtr context = createContext(&o);
  ASSERT_TRUE(context);
  const banet_config_info c = configOf(context.get());
  EXPECT_EQ(c.precision, BANET_PRECISION_FP16) << describe(c);
  EXPECT_EQ(c.fp16_emulated, 1) << describe(c);
  EXPECT_EQ(c.storage, BANET_STORAGE_BUFFER) << describe(c);
  EXPECT_EQ(c.channel_block, 8) << describe(c);
  EXPECT_EQ(c.muladd, BANET_MULADD_FMA) << describe(c);
  EXPECT_EQ(c.tiles, BANET_TILES_GPU) << describe(c);
  EXPECT_STREQ(c.name, "f16e_cb8_fma_gpu");
}

// BANET_PRECISION_FP16 is fp16 arithmetic: refused with the extension's name on a device
// without cl_khr_fp16 (as PoCL's CPU device), never a silent fallback to another precision.
TEST(ApiConfig, Fp16ArithmeticNeedsClKhrFp16) {
  ContextPtr probe = createContext();
  ASSERT_TRUE(probe);
  const bool has_fp16 = deviceOf(probe.get()).fp16_compute != 0;
  probe.reset();
  banet_options o = defaults();
  o.precision = BANET_PRECISION_FP16;
  if (has_fp16) {
    ContextPtr context = createContext(&o);
    ASSERT_TRUE(context);
    const banet_config_info c = configOf(context.get());
    EXPECT_EQ(c.precision, BANET_PRECISION_FP16);
    EXPECT_EQ(c.fp16_emulated, 0);
    GTEST_SKIP() << "the device has cl_khr_fp16: fp16 arithmetic is used, nothing to refuse";
  }
  EXPECT_TRUE(createFails(o, BANET_UNSUPPORTED, "cl_khr_fp16"));
  EXPECT_STREQ(banet_status_name(BANET_UNSUPPORTED), "BANET_UNSUPPORTED");
  // The same through the spec, and through the C++ wrapper's exception.
  o = defaults();
  o.config = "precision=fp16";
  EXPECT_TRUE(createFails(o, BANET_UNSUPPORTED, "cl_khr_fp16"));
  try {
    banet::Context::create(weightsPath(), o);
    FAIL() << "fp16 arithmetic loaded without cl_khr_fp16";
  } catch (const banet::Exception& e) {
    EXPECT_EQ(e.status(), BANET_UNSUPPORTED);
  }
}

TEST(ApiConfig, BadValuesAreInvalidArguments) {
  banet_options o = defaults();
  storeInt(o.precision, 3);
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT, "options->precision 3"));
  for (int cb : {-4, 1, 2, 12, 32}) {
    o = defaults();
    o.channel_block = cb;
    EXPECT_TRUE(createFails(
        o, BANET_INVALID_ARGUMENT,
        "options->channel_block " + std::to_string(cb) + " is not 0 (auto), 4, 8 or 16"));
  }
  o = defaults();
  storeInt(o.storage, 3);
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT, "options->storage 3 is not a banet_storage"));
  o = defaults();
  storeInt(o.muladd, -1);
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT, "options->muladd -1 is not a banet_muladd"));
  o = defaults();
  storeInt(o.tiles, 7);
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT, "options->tiles 7 is not a banet_tiles"));
  for (const char* spec : {"cb=5", "storage=texture", "fast", "precision=fp8", "tiles=dsp,cb=4"}) {
    o = defaults();
    o.config = spec;
    EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT,
                            std::string("options->config: config '") + spec + "'"));
  }
  // The names (of values outside the enums: c_api_check.c).
  EXPECT_STREQ(banet_storage_name(BANET_STORAGE_AUTO), "auto");
  EXPECT_STREQ(banet_storage_name(BANET_STORAGE_IMAGE), "image");
  EXPECT_STREQ(banet_muladd_name(BANET_MULADD_MAD), "mad");
  EXPECT_STREQ(banet_tiles_name(BANET_TILES_GPU), "gpu");
  EXPECT_STREQ(banet_precision_name(BANET_PRECISION_FP16_STORAGE), "fp16-storage");
  EXPECT_STREQ(banet_timing_source_name(BANET_TIMING_HOST), "host");
}

// Image storage holds 4 channels per texel: an explicit other channel block with images is
// a conflict, however each is asked for; images with an auto block get 4 (above).
TEST(ApiConfig, ImageStorageWithAnotherChannelBlockIsAConflict) {
  const ScopedEnv no_override("BANET_CONFIG", "");
  banet_options o = defaults();
  o.storage = BANET_STORAGE_IMAGE;
  o.channel_block = 8;
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT,
                          "needs channel block 4, but options->storage BANET_STORAGE_IMAGE asks "
                          "for images and options->channel_block for channel block 8"));
  o = defaults();
  o.channel_block = 16;
  o.config = "storage=image";
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT,
                          "options->config 'storage=image' asks for images and "
                          "options->channel_block for channel block 16"));
  o = defaults();
  o.storage = BANET_STORAGE_IMAGE;
  o.config = "cb=16";
  EXPECT_TRUE(
      createFails(o, BANET_INVALID_ARGUMENT, "options->config 'cb=16' for channel block 16"));
  o = defaults();
  o.config = "storage=image,cb=8";
  EXPECT_TRUE(createFails(o, BANET_INVALID_ARGUMENT,
                          "options->config 'storage=image,cb=8' asks for images with channel "
                          "block 8"));
}

TEST(ApiConfig, InfoRejectsBadArguments) {
  banet_config_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_config_info(nullptr, &info), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("context is NULL"), std::string::npos);
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  EXPECT_EQ(banet_get_config_info(context.get(), nullptr), BANET_INVALID_ARGUMENT);
  info.struct_size = sizeof(info) - 1;
  EXPECT_EQ(banet_get_config_info(context.get(), &info), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("info->struct_size"), std::string::npos);
}

// A caller built against the first release passes its smaller banet_options and
// banet_timings: the fields added since keep their defaults / are not written.
TEST(ApiConfig, FirstReleaseStructSizesAreAccepted) {
  struct OldOptions {  // banet.h of 0.1.0
    size_t struct_size;
    banet_device_kind device;
    int platform_index;
    int device_index;
    banet_precision precision;
    const char* cache_dir;
    int profiling;
  };
  union {
    banet_options current;
    unsigned char bytes[sizeof(banet_options)];
  } options;
  std::memset(options.bytes, 0x7F, sizeof(options.bytes));  // garbage after the old struct
  OldOptions old{};
  old.struct_size = sizeof(OldOptions);
  old.device = BANET_DEVICE_AUTO;
  old.precision = BANET_PRECISION_FP32;
  old.profiling = 1;
  std::memcpy(options.bytes, &old, sizeof(old));
  banet_context* raw = nullptr;
  ASSERT_EQ(banet_create(weightsPath().c_str(), &options.current, &raw), BANET_OK)
      << banet_last_error();
  ContextPtr context(raw);
  const banet_config_info c = configOf(context.get());
  EXPECT_EQ(c.precision, BANET_PRECISION_FP32);
  EXPECT_EQ(c.fp16_emulated, 0);

  disparity(context.get(), fixture("64x96").pair);
  struct OldTimings {
    size_t struct_size;
    double total_ms;
    double stage_ms[BANET_STAGE_COUNT];
  };
  union {
    banet_timings current;
    unsigned char bytes[sizeof(banet_timings)];
  } timings;
  std::memset(timings.bytes, 0x5A, sizeof(timings.bytes));
  timings.current.struct_size = sizeof(OldTimings);
  ASSERT_EQ(banet_get_timings(context.get(), &timings.current), BANET_OK) << banet_last_error();
  EXPECT_GT(timings.current.total_ms, 0.0);
  for (std::size_t i = sizeof(OldTimings); i < sizeof(banet_timings); ++i)
    EXPECT_EQ(timings.bytes[i], 0x5A) << "byte " << i << " after the old struct was written";
  // Sizes between the old and the current struct are neither.
  timings.current.struct_size = sizeof(OldTimings) + 1;
  if (timings.current.struct_size < sizeof(banet_timings)) {
    EXPECT_EQ(banet_get_timings(context.get(), &timings.current), BANET_INVALID_ARGUMENT);
  }
}

// The machine's set-up, not the call, is wrong: a device status (the CLI exits 5), not
// BANET_INVALID_ARGUMENT (the CLI's "input file" exit 3).
TEST(ApiConfig, BadEnvironmentIsADeviceStatus) {
  banet_context* context = nullptr;
  for (const char* spec : {"nonsense", "0:-1"}) {
    const ScopedEnv env("BANET_DEVICE", spec);
    EXPECT_EQ(banet_create(weightsPath().c_str(), nullptr, &context), BANET_DEVICE_NOT_FOUND)
        << spec;
    EXPECT_NE(std::string(banet_last_error()).find("BANET_DEVICE='" + std::string(spec) + "'"),
              std::string::npos)
        << banet_last_error();
    EXPECT_EQ(context, nullptr);
  }
  const ScopedEnv env("BANET_KERNEL_DIR", "/nonexistent/banet-kernels");
  EXPECT_EQ(banet_create(weightsPath().c_str(), nullptr, &context), BANET_OPENCL_ERROR);
  EXPECT_NE(std::string(banet_last_error()).find("cannot read kernel override"), std::string::npos)
      << banet_last_error();
  EXPECT_EQ(context, nullptr);
}

}  // namespace
}  // namespace banet_api_test
