// Command-line parsing of banet_stereo: values, combinations, usage errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "stereo/options.h"
#include "stereo/stereo_net.h"

namespace banet::stereo {
namespace {

ParseResult parse(std::vector<std::string> args) {
  args.insert(args.begin(), "banet_stereo");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return parseArguments(static_cast<int>(argv.size()), argv.data());
}

TEST(CliOptions, SinglePairWithEveryOutput) {
  const auto r = parse(
      {"--left",        "l.png",       "--right=r.png", "--output",        "d.pfm",     "--color",
       "c.png",         "--attention", "a.png",         "--confidence",    "k.png",     "--depth",
       "z.pfm",         "--focal",     "721.5",         "--baseline=0.54", "--scale",   "0.5",
       "--device",      "1:2",         "--precision",   "fp16-storage",    "--timings", "--quiet",
       "--color-range", "0:64",        "--model",       "m.safetensors"});
  ASSERT_EQ(r.error, "");
  const Options& o = r.options;
  EXPECT_EQ(o.left, "l.png");
  EXPECT_EQ(o.right, "r.png");
  EXPECT_EQ(o.output, "d.pfm");
  EXPECT_EQ(o.depth, "z.pfm");
  EXPECT_DOUBLE_EQ(*o.focal, 721.5);
  EXPECT_DOUBLE_EQ(*o.baseline, 0.54);
  EXPECT_DOUBLE_EQ(o.scale, 0.5);
  EXPECT_EQ(o.device.kind, BANET_DEVICE_EXPLICIT);
  EXPECT_EQ(o.device.platform, 1);
  EXPECT_EQ(o.device.device, 2);
  EXPECT_EQ(o.precision, BANET_PRECISION_FP16_STORAGE);
  EXPECT_TRUE(o.timings);
  EXPECT_TRUE(o.quiet);
  ASSERT_TRUE(o.color_range.has_value());
  EXPECT_FLOAT_EQ(o.color_range->hi, 64.f);
  EXPECT_EQ(o.model, "m.safetensors");
}

TEST(CliOptions, KernelConfiguration) {
  auto options = [](std::vector<std::string> more) {
    std::vector<std::string> args = {"--left", "l.png", "--right", "r.png", "--output", "d.pfm"};
    args.insert(args.end(), more.begin(), more.end());
    const auto r = parse(args);
    EXPECT_EQ(r.error, "") << ::testing::PrintToString(more);
    return r.options;
  };
  const Options auto_config = options({});
  EXPECT_EQ(auto_config.precision, BANET_PRECISION_FP32);
  EXPECT_EQ(auto_config.channel_block, 0);
  EXPECT_EQ(auto_config.storage, BANET_STORAGE_AUTO);
  EXPECT_EQ(auto_config.muladd, BANET_MULADD_AUTO);
  EXPECT_EQ(auto_config.tiles, BANET_TILES_AUTO);
  EXPECT_EQ(auto_config.config, "");

  const Options o = options({"--precision", "fp16", "--cb", "4", "--storage=image", "--muladd",
                             "mad", "--tiles", "gpu", "--config", "cpu,cb=8"});
  EXPECT_EQ(o.precision, BANET_PRECISION_FP16);
  EXPECT_EQ(o.channel_block, 4);
  EXPECT_EQ(o.storage, BANET_STORAGE_IMAGE);
  EXPECT_EQ(o.muladd, BANET_MULADD_MAD);
  EXPECT_EQ(o.tiles, BANET_TILES_GPU);
  EXPECT_EQ(o.config, "cpu,cb=8");  // checked by banet_create (a usage error when bad)

  EXPECT_EQ(options({"--precision", "fp16-storage"}).precision, BANET_PRECISION_FP16_STORAGE);
  EXPECT_EQ(options({"--precision", "fp32"}).precision, BANET_PRECISION_FP32);
  EXPECT_EQ(options({"--cb", "auto", "--storage", "image"}).channel_block, 0);
  EXPECT_EQ(options({"--cb", "16", "--storage", "buffer"}).channel_block, 16);
  EXPECT_EQ(options({"--cb", "8"}).storage, BANET_STORAGE_AUTO);
  EXPECT_EQ(options({"--muladd", "fma"}).muladd, BANET_MULADD_FMA);
  EXPECT_EQ(options({"--tiles", "cpu"}).tiles, BANET_TILES_CPU);
  EXPECT_EQ(options({"--storage", "buffer", "--storage", "auto"}).storage, BANET_STORAGE_AUTO);
}

TEST(CliOptions, ConfigAndTimingsText) {
  banet_config_info c{};
  c.precision = BANET_PRECISION_FP32;
  c.storage = BANET_STORAGE_IMAGE;
  c.channel_block = 4;
  c.muladd = BANET_MULADD_MAD;
  c.tiles = BANET_TILES_GPU;
  EXPECT_EQ(describeConfig(c), "fp32, image storage, cb 4, mad, gpu tiles");
  c.precision = BANET_PRECISION_FP16;
  c.fp16_emulated = 1;
  c.storage = BANET_STORAGE_BUFFER;
  c.channel_block = 16;
  c.muladd = BANET_MULADD_FMA;
  c.tiles = BANET_TILES_CPU;
  EXPECT_EQ(describeConfig(c), "fp16 (emulated), buffer storage, cb 16, fma, cpu tiles");

  banet_timings t{};
  t.struct_size = sizeof(t);
  t.total_ms = 12.34;
  for (int s = 0; s < BANET_STAGE_COUNT; ++s) t.stage_ms[s] = s + 1.25;
  t.source = BANET_TIMING_DEVICE;
  EXPECT_EQ(formatTimings(t),
            "total 12.3 ms; features 1.2 ms, correlation 2.2 ms, attention 3.2 ms, "
            "detail_aggregation 4.2 ms, smooth_aggregation 5.2 ms, regression_upsample 6.2 ms "
            "(stage times: device timestamps)");
  t.source = BANET_TIMING_HOST;
  t.stage_ms[BANET_STAGE_ATTENTION] = NAN;
  const std::string host = formatTimings(t);
  EXPECT_NE(host.find("correlation 2.2 ms, attention n/a, detail"), std::string::npos) << host;
  EXPECT_NE(host.find("(stage times: host clock"), std::string::npos) << host;
  // Profiling on, but no usable time at all (rusticl's first pass): never "0.0 ms".
  t.source = BANET_TIMING_NONE;
  for (double& ms : t.stage_ms) ms = NAN;
  const std::string none = formatTimings(t);
  EXPECT_NE(none.find("; features n/a, correlation n/a"), std::string::npos) << none;
  EXPECT_EQ(none.find("0.0 ms"), std::string::npos) << none;
  EXPECT_NE(none.find("(stage times: n/a"), std::string::npos) << none;
}

TEST(CliOptions, DeviceSpecs) {
  EXPECT_EQ(parseDeviceSpec("auto")->kind, BANET_DEVICE_AUTO);
  EXPECT_EQ(parseDeviceSpec("cpu")->kind, BANET_DEVICE_CPU);
  EXPECT_EQ(parseDeviceSpec("gpu")->kind, BANET_DEVICE_GPU);
  EXPECT_EQ(parseDeviceSpec("0:0")->kind, BANET_DEVICE_EXPLICIT);
  for (const char* bad : {"", "GPU", "1", "1:", ":1", "-1:0", "a:b", "1:2:3", "0:1x"})
    EXPECT_FALSE(parseDeviceSpec(bad).has_value()) << bad;
}

TEST(CliOptions, UsageErrorsNameTheProblem) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "--left and --right are required"},
      {{"--left", "l.png"}, "--left and --right are required"},
      {{"--left", "l.png", "--right", "r.png"}, "nothing to write"},
      {{"--bogus"}, "unknown argument '--bogus'"},
      {{"--left"}, "--left needs a value"},
      {{"--left", ""}, "--left needs a non-empty path"},
      {{"--timings=1"}, "--timings takes no value"},
      {{"--help=yes"}, "--help takes no value"},
      {{"--left", "l", "--right"}, "--right needs a value"},
      // The first problem on the line is the one named.
      {{"--bogus=1", "--scale", "0"}, "unknown argument '--bogus'"},
      {{"--scale", "0", "--bogus"}, "--scale needs a number in (0, 8] (got '0')"},
      {{"--scale", "0", "--scale", "1"}, "--scale needs a number in (0, 8] (got '0')"},
      {{"stray"}, "unknown argument 'stray'"},
      {{"--scale", "0"}, "--scale needs a number in (0, 8]"},
      {{"--scale", "half"}, "--scale needs a number"},
      {{"--focal", "-3"}, "--focal needs a number > 0"},
      {{"--baseline", "nan"}, "--baseline needs a number > 0"},
      {{"--color-range", "5:5"}, "--color-range needs MIN:MAX"},
      {{"--precision", "int8"}, "--precision needs fp32, fp16-storage or fp16"},
      {{"--cb", "12"}, "--cb needs auto, 4, 8 or 16"},
      {{"--cb", "4x"}, "--cb needs auto, 4, 8 or 16"},
      {{"--storage", "texture"}, "--storage needs auto, buffer or image"},
      {{"--muladd", "fms"}, "--muladd needs auto, fma or mad"},
      {{"--tiles", "dsp"}, "--tiles needs auto, cpu or gpu"},
      {{"--config", ""}, "--config needs a spec"},
      {{"--left", "l", "--right", "r", "--output", "d.pfm", "--storage", "image", "--cb", "8"},
       "--storage image holds 4 channels per texel: it needs --cb 4 or auto, got --cb 8"},
      {{"--device", "any"}, "--device needs auto, cpu, gpu"},
      {{"--left", "l", "--right", "r", "--output", "d.exr"}, "--output needs a .pfm"},
      {{"--left", "l", "--right", "r", "--depth", "z.png", "--focal", "1", "--baseline", "1"},
       "--depth writes a .pfm"},
      {{"--left", "l", "--right", "r", "--depth", "z.pfm", "--focal", "1"},
       "--depth needs --focal (pixels) and --baseline"},
      {{"--list", "p.txt", "--left", "l"}, "--list replaces --left"},
      {{"--list", "p.txt", "--color", "c.png"}, "--list writes the disparity of each line"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = parse(args);
    EXPECT_NE(r.error.find(message), std::string::npos)
        << "args: " << ::testing::PrintToString(args) << "\nerror: " << r.error;
  }
}

TEST(CliOptions, HelpAndVersionNeedNothingElse) {
  EXPECT_EQ(parse({"--help"}).error, "");
  EXPECT_TRUE(parse({"-h"}).options.help);
  EXPECT_EQ(parse({"--version"}).error, "");
  EXPECT_EQ(parse({"--list", "pairs.txt"}).error, "");
}

TEST(CliOptions, DisparityFormatByExtension) {
  EXPECT_EQ(disparityFormatOf("a/b.pfm"), DisparityFormat::kPfm);
  EXPECT_EQ(disparityFormatOf("B.PFM"), DisparityFormat::kPfm);
  EXPECT_EQ(disparityFormatOf("x.png"), DisparityFormat::kKittiPng);
  EXPECT_EQ(disparityFormatOf("x.jpg"), DisparityFormat::kUnknown);
  EXPECT_EQ(disparityFormatOf("png"), DisparityFormat::kUnknown);
}

TEST(CliOptions, UsageListsEveryOption) {
  const std::string usage = usageText();
  for (const char* option :
       {"--model",    "--left",        "--right",     "--list",       "--scale",   "--output",
        "--color",    "--color-range", "--attention", "--confidence", "--depth",   "--focal",
        "--baseline", "--device",      "--precision", "--cache-dir",  "--timings", "--quiet",
        "--help",     "--version",     "--cb",        "--storage",    "--muladd",  "--tiles",
        "--config",   "fp16-storage"})
    EXPECT_NE(usage.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace banet::stereo
