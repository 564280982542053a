// Command line of banet_stereo: parsing and checking into Options (docs/cli.md).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "banet/banet.h"

namespace banet::stereo {

struct DeviceSpec {
  banet_device_kind kind = BANET_DEVICE_AUTO;
  int platform = 0;  // BANET_DEVICE_EXPLICIT only
  int device = 0;
};

struct ColorRange {
  float lo = 0.f;
  float hi = 1.f;
};

struct Options {
  std::string model;  // empty: the default model (model_path.h)
  std::string left, right;
  std::string list;  // "left right output" lines instead of --left/--right/--output
  std::string output, color, attention, confidence, depth;
  std::optional<double> focal;     // pixels of the input images
  std::optional<double> baseline;  // metres (any unit: depth comes out in it)
  std::optional<ColorRange> color_range;
  double scale = 1.0;
  DeviceSpec device;
  // The kernel configuration (banet_options): auto fields are the device's choice.
  banet_precision precision = BANET_PRECISION_FP32;
  int channel_block = 0;  // 0: auto
  banet_storage storage = BANET_STORAGE_AUTO;
  banet_muladd muladd = BANET_MULADD_AUTO;
  banet_tiles tiles = BANET_TILES_AUTO;
  std::string config;     // overrides applied last (banet_options.config, --config)
  std::string cache_dir;  // compiled kernels kept across runs (banet_options.cache_dir)
  bool timings = false;
  bool quiet = false;
  bool help = false;
  bool version = false;
};

struct ParseResult {
  Options options;
  std::string error;  // non-empty: a usage error (exit 2), the message names the problem
};

// The grammar of host/tools/cli/command_line.h. Checks each value and the combination
// (--list excludes --left/--right/--output; --depth needs --focal and --baseline; at least
// one output). --help / --version skip the combination checks.
ParseResult parseArguments(int argc, const char* const* argv);

// "auto", "cpu", "gpu" or "PLATFORM:DEVICE" (indices as banet_devices lists them).
std::optional<DeviceSpec> parseDeviceSpec(const std::string& text);
// The --device option of banet_stereo and banet_eval: "" or the usage error's "needs ...".
std::string storeDeviceSpec(const std::string& text, DeviceSpec* device);

// The --precision values: fp32; fp16-storage (half-precision tensors, fp32 arithmetic);
// fp16 (half arithmetic too, needs cl_khr_fp16).
const std::vector<std::pair<std::string, banet_precision>>& precisionChoices();

// The help: usage lines, every option with its meaning and default, exit codes.
std::string usageText();

enum class DisparityFormat { kPfm, kKittiPng, kUnknown };
// By the extension, case-insensitive: .pfm or .png.
DisparityFormat disparityFormatOf(const std::string& path);

}  // namespace banet::stereo
