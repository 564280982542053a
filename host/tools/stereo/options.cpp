#include "stereo/options.h"

#include <cctype>
#include <cstdlib>

#include "cli/command_line.h"

namespace banet::stereo {
namespace {

bool parseIndex(const std::string& text, int* value) {
  if (text.empty() || text.size() > 6) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  *value = std::atoi(text.c_str());
  return true;
}

std::optional<ColorRange> parseColorRange(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  double lo = 0, hi = 0;
  if (!cli::parseNumber(text.substr(0, colon), &lo) ||
      !cli::parseNumber(text.substr(colon + 1), &hi) || !(hi > lo))
    return std::nullopt;
  return ColorRange{static_cast<float>(lo), static_cast<float>(hi)};
}

// Checks that need every option: returns the usage error or "".
std::string checkCombination(const Options& o) {
  if (!o.list.empty()) {
    if (!o.left.empty() || !o.right.empty() || !o.output.empty())
      return "--list replaces --left, --right and --output (each list line is "
             "\"left right output\")";
    if (!o.color.empty() || !o.attention.empty() || !o.confidence.empty() || !o.depth.empty())
      return "--list writes the disparity of each line only; --color, --attention, "
             "--confidence and --depth need a single pair (--left/--right)";
  } else {
    if (o.left.empty() || o.right.empty()) return "--left and --right are required (or --list)";
    if (o.output.empty() && o.color.empty() && o.attention.empty() && o.confidence.empty() &&
        o.depth.empty())
      return "nothing to write: give --output, --color, --attention, --confidence or --depth";
  }
  if (!o.output.empty() && disparityFormatOf(o.output) == DisparityFormat::kUnknown)
    return "--output needs a .pfm (float) or .png (KITTI 16-bit) file name, got '" + o.output + "'";
  if (!o.depth.empty() && disparityFormatOf(o.depth) != DisparityFormat::kPfm)
    return "--depth writes a .pfm file, got '" + o.depth + "'";
  if (!o.depth.empty() && (!o.focal || !o.baseline))
    return "--depth needs --focal (pixels) and --baseline";
  if (o.storage == BANET_STORAGE_IMAGE && o.channel_block != 0 && o.channel_block != 4)
    return "--storage image holds 4 channels per texel: it needs --cb 4 or auto, got --cb " +
           std::to_string(o.channel_block);
  return "";
}

constexpr const char* kDescription =
    "usage: banet_stereo --left L --right R [outputs] [options]\n"
    "       banet_stereo --list pairs.txt [options]\n\n"
    "Disparity of a rectified stereo pair with BANet-2D or BANet-3D (the network the\n"
    "model file holds) on an OpenCL device.";
constexpr const char* kExitCodes =
    "exit codes: 0 ok, 2 usage, 3 input/output file, 4 model, 5 device, 1 internal error";

cli::OptionSetter positive(std::optional<double>* field) {
  return [field](const std::string& v) {
    double x = 0;
    if (!cli::parseNumber(v, &x) || !(x > 0)) return std::string("needs a number > 0");
    *field = x;
    return std::string();
  };
}

// Every option of banet_stereo, stored into `o`, with its help.
void defineOptions(CLI::App& app, Options& o) {
  cli::configure(app, kDescription, kExitCodes);
  app.option_defaults()->group("inputs");
  cli::addPath(app, "--left", &o.left,
               "the pair's left image (any format OpenCV reads; the same size\n"
               "as --right, at least 32x32 after --scale)");
  cli::addPath(app, "--right", &o.right, "the pair's right image, rectified with --left");
  cli::addPath(app, "--list", &o.list,
               "many pairs: lines \"left right output\" (relative paths are\n"
               "relative to the list's folder; '#' starts a comment);\n"
               "progress on stderr");
  auto scale = [&o](const std::string& v) {
    if (!cli::parseNumber(v, &o.scale) || !(o.scale > 0) || o.scale > 8)
      return std::string("needs a number in (0, 8]");
    return std::string();
  };
  cli::addValue(app, "--scale", "F", scale,
                "resize both images by F (INTER_AREA) before the network,\n"
                "e.g. 0.5 for half size (default 1); outputs have the resized\n"
                "size and disparities are in its pixels");

  app.option_defaults()->group("outputs (at least one; parent folders are created)");
  cli::addPath(app, "--output", &o.output,
               "disparity: .pfm float pixels, .png KITTI 16-bit (value/256)");
  cli::addPath(app, "--color", &o.color,
               "colour-mapped disparity with a legend in pixels (PNG/JPEG)");
  auto color_range = [&o](const std::string& v) {
    o.color_range = parseColorRange(v);
    return o.color_range ? std::string() : std::string("needs MIN:MAX with MIN < MAX");
  };
  cli::addValue(app, "--color-range", "MIN:MAX", color_range,
                "fixed range of --color (default: the disparity's range)");
  cli::addPath(app, "--attention", &o.attention,
               "attention map A, 8-bit grey (255 = detail branch leads)");
  cli::addPath(app, "--confidence", &o.confidence,
               "confidence, 8-bit grey (255 = all probability within 4 px)");
  cli::addPath(app, "--depth", &o.depth,
               "depth f*B/d as .pfm (d <= 0: +inf); needs --focal, --baseline");
  cli::addValue(app, "--focal", "PX", positive(&o.focal),
                "focal length in pixels of the input images (before --scale)");
  cli::addValue(app, "--baseline", "B", positive(&o.baseline),
                "stereo baseline (metres; depth comes out in its unit)");

  app.option_defaults()->group("model and device");
  cli::addPath(app, "--model", &o.model,
               "BANet-2D or BANet-3D safetensors (default: the shipped\n"
               "model, models/banet2d.safetensors)");
  cli::addValue(
      app, "--device", "SPEC", [&o](const std::string& v) { return storeDeviceSpec(v, &o.device); },
      "auto (default: BANET_DEVICE, else first GPU, else CPU), cpu,\n"
      "gpu or PLATFORM:DEVICE as banet_devices lists them");
  cli::addChoice(app, "--precision", &o.precision, precisionChoices(),
                 "fp32 (default); fp16-storage: half-precision tensors and\n"
                 "weights, fp32 arithmetic; fp16: half arithmetic too (needs\n"
                 "cl_khr_fp16: refused with exit code 5 on devices without it)");
  cli::addPath(app, "--cache-dir", &o.cache_dir,
               "keep compiled kernels in DIR (created if missing), so later\n"
               "runs skip the OpenCL compiler; safe to delete",
               "DIR");

  app.option_defaults()->group(
      "kernel configuration (default auto: the device's choice, as banet_devices shows)");
  cli::addChoice(app, "--cb", &o.channel_block, {{"auto", 0}, {"4", 4}, {"8", 8}, {"16", 16}},
                 "channel block: the tensors' innermost dimension");
  cli::addChoice(app, "--storage", &o.storage,
                 {{"auto", BANET_STORAGE_AUTO},
                  {"buffer", BANET_STORAGE_BUFFER},
                  {"image", BANET_STORAGE_IMAGE}},
                 "buffer: channel-blocked buffers; image: RGBA images, cb 4");
  cli::addChoice(
      app, "--muladd", &o.muladd,
      {{"auto", BANET_MULADD_AUTO}, {"fma", BANET_MULADD_FMA}, {"mad", BANET_MULADD_MAD}},
      "fma (exact) or mad (fastest; auto: fma where it is native)");
  cli::addChoice(app, "--tiles", &o.tiles,
                 {{"auto", BANET_TILES_AUTO}, {"cpu", BANET_TILES_CPU}, {"gpu", BANET_TILES_GPU}},
                 "work-item tiles and work-group sizes of a CPU or a GPU");
  auto config = [&o](const std::string& v) {
    o.config = v;
    return v.empty() ? std::string("needs a spec such as gpu or cb=4,storage=image")
                     : std::string();
  };
  cli::addValue(app, "--config", "SPEC", config,
                "overrides applied after the flags: gpu, cpu, or key=value\n"
                "pairs, e.g. cb=4,storage=image,muladd=mad,tiles=gpu\n"
                "(keys cb, storage, precision, muladd, tiles, conv3x3; docs/cli.md);\n"
                "env BANET_CONFIG may change the configuration too; the one\n"
                "in use is printed at the start");

  app.option_defaults()->group("other");
  app.add_flag("--timings", o.timings,
               "per-stage times of each pair on stderr (\"n/a\" where the\n"
               "driver gives none), and where they come from");
  app.add_flag("--quiet", o.quiet, "only errors and warnings on stderr");
  app.add_flag("-h,--help", o.help, "this help");
  app.add_flag("--version", o.version, "the versions of banet_stereo and libbanet");
}

}  // namespace

DisparityFormat disparityFormatOf(const std::string& path) {
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : std::string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".pfm") return DisparityFormat::kPfm;
  if (ext == ".png") return DisparityFormat::kKittiPng;
  return DisparityFormat::kUnknown;
}

std::optional<DeviceSpec> parseDeviceSpec(const std::string& text) {
  if (text == "auto") return DeviceSpec{BANET_DEVICE_AUTO, 0, 0};
  if (text == "cpu") return DeviceSpec{BANET_DEVICE_CPU, 0, 0};
  if (text == "gpu") return DeviceSpec{BANET_DEVICE_GPU, 0, 0};
  const auto colon = text.find(':');
  DeviceSpec spec{BANET_DEVICE_EXPLICIT, 0, 0};
  if (colon == std::string::npos || !parseIndex(text.substr(0, colon), &spec.platform) ||
      !parseIndex(text.substr(colon + 1), &spec.device))
    return std::nullopt;
  return spec;
}

std::string storeDeviceSpec(const std::string& text, DeviceSpec* device) {
  const auto spec = parseDeviceSpec(text);
  if (!spec) return "needs auto, cpu, gpu or PLATFORM:DEVICE (e.g. 0:1)";
  *device = *spec;
  return "";
}

const std::vector<std::pair<std::string, banet_precision>>& precisionChoices() {
  static const std::vector<std::pair<std::string, banet_precision>> choices = {
      {"fp32", BANET_PRECISION_FP32},
      {"fp16-storage", BANET_PRECISION_FP16_STORAGE},
      {"fp16", BANET_PRECISION_FP16}};
  return choices;
}

ParseResult parseArguments(int argc, const char* const* argv) {
  ParseResult result;
  CLI::App app;
  defineOptions(app, result.options);
  result.error = cli::parse(app, argc, argv);
  const Options& o = result.options;
  if (result.error.empty() && !o.help && !o.version) result.error = checkCombination(o);
  return result;
}

std::string usageText() {
  Options unused;
  CLI::App app;
  defineOptions(app, unused);
  return app.help();
}

}  // namespace banet::stereo
