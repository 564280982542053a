// Command-line parsing of banet_stereo: values, combinations, usage errors.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "stereo/options.h"

namespace banet::stereo {
namespace {

ParseResult parse(std::vector<std::string> args) {
  args.insert(args.begin(), "banet_stereo");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return parseArguments(static_cast<int>(argv.size()), argv.data());
}

TEST(CliOptions, SinglePairWithEveryOutput) {
  const auto r = parse({"--left",        "l.png",        "--right=r.png", "--output",
                        "d.pfm",         "--color",      "c.png",         "--attention",
                        "a.png",         "--confidence", "k.png",         "--depth",
                        "z.pfm",         "--focal",      "721.5",         "--baseline=0.54",
                        "--scale",       "0.5",          "--device",      "1:2",
                        "--precision",   "fp16",         "--timings",     "--quiet",
                        "--color-range", "0:64",         "--model",       "m.safetensors"});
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
      {{"--scale", "0"}, "--scale needs a number in (0, 8]"},
      {{"--scale", "half"}, "--scale needs a number"},
      {{"--focal", "-3"}, "--focal needs a number > 0"},
      {{"--baseline", "nan"}, "--baseline needs a number > 0"},
      {{"--color-range", "5:5"}, "--color-range needs MIN:MAX"},
      {{"--precision", "int8"}, "--precision needs fp32 or fp16"},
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
       {"--model",     "--left",    "--right",       "--list",      "--scale",
        "--output",    "--color",   "--color-range", "--attention", "--confidence",
        "--depth",     "--focal",   "--baseline",    "--device",    "--precision",
        "--cache-dir", "--timings", "--quiet",       "--help",      "--version"})
    EXPECT_NE(usage.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace banet::stereo
