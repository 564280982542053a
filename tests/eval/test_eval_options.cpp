// banet_eval's command line.
#include <gtest/gtest.h>

#include <vector>

#include "eval/eval_options.h"

namespace banet::eval {
namespace {

EvalParseResult parse(std::vector<const char*> args) {
  args.insert(args.begin(), "banet_eval");
  return parseEvalArguments(static_cast<int>(args.size()), args.data());
}

TEST(EvalOptions, ListWithEveryOption) {
  const EvalParseResult r =
      parse({"--list",  "p.txt",       "--gt-format",  "png8",          "--gt-scale=4",
             "--scale", "0.5",         "--model",      "m.safetensors", "--device",
             "0:1",     "--precision", "fp16-storage", "--no-sgbm",     "--json",
             "o.json",  "--error-map", "maps",         "--per-pair",    "--quiet"});
  ASSERT_EQ(r.error, "");
  const EvalOptions& o = r.options;
  EXPECT_EQ(o.list, "p.txt");
  EXPECT_EQ(o.gt_format, GtFormat::kPng8);
  EXPECT_EQ(o.gt_scale, 4.0);
  EXPECT_EQ(o.scale, 0.5);
  EXPECT_EQ(o.device.kind, BANET_DEVICE_EXPLICIT);
  EXPECT_EQ(o.device.device, 1);
  EXPECT_EQ(o.precision, BANET_PRECISION_FP16_STORAGE);
  EXPECT_FALSE(o.sgbm);
  EXPECT_EQ(o.json, "o.json");
  EXPECT_EQ(o.error_map, "maps");
  EXPECT_TRUE(o.per_pair && o.quiet);
}

TEST(EvalOptions, DefaultsForASinglePair) {
  const EvalParseResult r = parse({"--left", "l.png", "--right", "r.png", "--gt", "g.pfm"});
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.options.gt_format, GtFormat::kAuto);
  EXPECT_EQ(r.options.scale, 1.0);
  EXPECT_TRUE(r.options.sgbm);
  EXPECT_EQ(r.options.sgbm_choice, SgbmChoice::kAuto);  // the fair baseline by default
  EXPECT_EQ(r.options.sgbm_disparities, 0);             // 0: by --sgbm's rule
  EXPECT_EQ(r.options.max_disparity, 0.0);
  EXPECT_FALSE(r.options.per_pair);
}

TEST(EvalOptions, SgbmChoiceAndRange) {
  const EvalParseResult fixed =
      parse({"--list", "p", "--sgbm", "fixed", "--sgbm-disparities", "64"});
  ASSERT_EQ(fixed.error, "");
  EXPECT_EQ(fixed.options.sgbm_choice, SgbmChoice::kFixed);
  EXPECT_EQ(fixed.options.sgbm_disparities, 64);
  const EvalParseResult automatic = parse({"--list", "p", "--sgbm=auto", "--max-disp", "211"});
  ASSERT_EQ(automatic.error, "");
  EXPECT_EQ(automatic.options.sgbm_choice, SgbmChoice::kAuto);
  EXPECT_EQ(automatic.options.max_disparity, 211.0);
  EXPECT_STREQ(sgbmChoiceName(SgbmChoice::kFixed), "fixed");
  EXPECT_STREQ(sgbmChoiceName(SgbmChoice::kAuto), "auto");
}

TEST(EvalOptions, UsageErrorsNameTheProblem) {
  const std::vector<std::pair<std::vector<const char*>, std::string>> cases = {
      {{}, "--left, --right and --gt are required (or --list)"},
      {{"--left", "l", "--right", "r"}, "--left, --right and --gt are required"},
      {{"--list", "p", "--gt", "g"}, "--list replaces --left, --right and --gt"},
      {{"--list", "p", "--scale", "1.5"}, "--scale needs a number in (0, 1] (got '1.5')"},
      {{"--list", "p", "--scale", "0"}, "--scale needs a number in (0, 1]"},
      {{"--list", "p", "--gt-format", "tiff"}, "--gt-format needs auto, pfm, kitti or png8"},
      {{"--list", "p", "--gt-scale", "-1"}, "--gt-scale needs a number > 0"},
      {{"--list", "p", "--gt-format", "kitti", "--gt-scale", "4"}, "--gt-scale applies to 8-bit"},
      {{"--list", "p", "--sgbm-disparities", "100"}, "needs a multiple of 16"},
      {{"--list", "p", "--sgbm", "best"}, "--sgbm needs auto or fixed"},
      {{"--list", "p", "--max-disp", "0"}, "--max-disp needs a number in (0, 4096]"},
      {{"--list", "p", "--device", "fast"}, "--device needs auto, cpu, gpu"},
      {{"--list", "p", "--precision", "int8"}, "--precision needs fp32, fp16-storage or fp16"},
      {{"--list", "p", "--frobnicate"}, "unknown argument '--frobnicate'"},
      {{"--list"}, "--list needs a value"},
      {{"--list", "p", "--no-sgbm=1"}, "--no-sgbm takes no value"},
  };
  for (const auto& [args, message] : cases) {
    const EvalParseResult r = parse(args);
    EXPECT_NE(r.error.find(message), std::string::npos) << "got: " << r.error;
  }
}

TEST(EvalOptions, HelpSkipsTheCombinationCheck) {
  EXPECT_EQ(parse({"--help"}).error, "");
  EXPECT_TRUE(parse({"-h"}).options.help);
  const std::string usage = evalUsageText();
  for (const char* option : {"--list",
                             "--left",
                             "--right",
                             "--gt",
                             "--gt-format",
                             "--gt-scale",
                             "--scale",
                             "--model",
                             "--device",
                             "--precision",
                             "--cache-dir",
                             "--no-sgbm",
                             "--sgbm-disparities",
                             "--sgbm ",
                             "--max-disp",
                             "--per-pair",
                             "--json",
                             "--error-map",
                             "--quiet",
                             "--help",
                             "--version",
                             "example",
                             "exit codes"})
    EXPECT_NE(usage.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace banet::eval
