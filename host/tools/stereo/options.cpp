#include "stereo/options.h"

#include <cctype>
#include <cstdlib>
#include <map>

#include "stereo/command_line.h"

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
  if (!parseNumber(text.substr(0, colon), &lo) || !parseNumber(text.substr(colon + 1), &hi) ||
      !(hi > lo))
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

std::optional<banet_precision> parsePrecision(const std::string& text) {
  if (text == "fp32") return BANET_PRECISION_FP32;
  if (text == "fp16-storage") return BANET_PRECISION_FP16_STORAGE;
  if (text == "fp16") return BANET_PRECISION_FP16;
  return std::nullopt;
}

std::optional<int> parseChannelBlock(const std::string& text) {
  if (text == "auto") return 0;
  if (text == "4" || text == "8" || text == "16") return std::atoi(text.c_str());
  return std::nullopt;
}

std::optional<banet_storage> parseStorage(const std::string& text) {
  if (text == "auto") return BANET_STORAGE_AUTO;
  if (text == "buffer") return BANET_STORAGE_BUFFER;
  if (text == "image") return BANET_STORAGE_IMAGE;
  return std::nullopt;
}

std::optional<banet_muladd> parseMulAdd(const std::string& text) {
  if (text == "auto") return BANET_MULADD_AUTO;
  if (text == "fma") return BANET_MULADD_FMA;
  if (text == "mad") return BANET_MULADD_MAD;
  return std::nullopt;
}

std::optional<banet_tiles> parseTiles(const std::string& text) {
  if (text == "auto") return BANET_TILES_AUTO;
  if (text == "cpu") return BANET_TILES_CPU;
  if (text == "gpu") return BANET_TILES_GPU;
  return std::nullopt;
}

ParseResult parseArguments(int argc, const char* const* argv) {
  ParseResult result;
  Options& o = result.options;
  using Setter = OptionSetter;
  auto path = [](std::string* field) {
    return Setter([field](const std::string& v) {
      *field = v;
      return v.empty() ? std::string("needs a non-empty path") : std::string();
    });
  };
  // A value out of a fixed set: `parse` gives it or nothing, `values` lists the set.
  auto choice = [](auto* field, auto parse, const char* values) {
    return Setter([field, parse, values](const std::string& v) {
      const auto value = parse(v);
      if (!value) return std::string("needs ") + values;
      *field = *value;
      return std::string();
    });
  };
  auto positive = [](std::optional<double>* field) {
    return Setter([field](const std::string& v) {
      double x = 0;
      if (!parseNumber(v, &x) || !(x > 0)) return std::string("needs a number > 0");
      *field = x;
      return std::string();
    });
  };
  const std::map<std::string, Setter> valued = {
      {"--model", path(&o.model)},
      {"--left", path(&o.left)},
      {"--right", path(&o.right)},
      {"--list", path(&o.list)},
      {"--output", path(&o.output)},
      {"--color", path(&o.color)},
      {"--attention", path(&o.attention)},
      {"--confidence", path(&o.confidence)},
      {"--depth", path(&o.depth)},
      {"--cache-dir", path(&o.cache_dir)},
      {"--focal", positive(&o.focal)},
      {"--baseline", positive(&o.baseline)},
      {"--scale",
       [&o](const std::string& v) {
         double x = 0;
         if (!parseNumber(v, &x) || !(x > 0) || x > 8)
           return std::string("needs a number in (0, 8]");
         o.scale = x;
         return std::string();
       }},
      {"--color-range",
       [&o](const std::string& v) {
         o.color_range = parseColorRange(v);
         return o.color_range ? std::string() : std::string("needs MIN:MAX with MIN < MAX");
       }},
      {"--device",
       [&o](const std::string& v) {
         const auto spec = parseDeviceSpec(v);
         if (!spec) return std::string("needs auto, cpu, gpu or PLATFORM:DEVICE (e.g. 0:1)");
         o.device = *spec;
         return std::string();
       }},
      {"--precision",
       [&o](const std::string& v) {
         const auto precision = parsePrecision(v);
         if (!precision) return std::string("needs ") + kPrecisionValues;
         o.precision = *precision;
         return std::string();
       }},
      {"--cb", choice(&o.channel_block, parseChannelBlock, "auto, 4, 8 or 16")},
      {"--storage", choice(&o.storage, parseStorage, "auto, buffer or image")},
      {"--muladd", choice(&o.muladd, parseMulAdd, "auto, fma or mad")},
      {"--tiles", choice(&o.tiles, parseTiles, "auto, cpu or gpu")},
      {"--config",
       [&o](const std::string& v) {
         o.config = v;
         return v.empty() ? std::string("needs a spec such as gpu or cb=4,storage=image")
                          : std::string();
       }},
  };
  const std::map<std::string, bool*> flags = {{"--timings", &o.timings},
                                              {"--quiet", &o.quiet},
                                              {"--help", &o.help},
                                              {"-h", &o.help},
                                              {"--version", &o.version}};

  result.error = parseCommandLine(argc, argv, valued, flags);
  if (!result.error.empty()) return result;
  if (!o.help && !o.version) result.error = checkCombination(o);
  return result;
}

std::string usageText() {
  return R"(usage: banet_stereo --left L --right R [outputs] [options]
       banet_stereo --list pairs.txt [options]

Disparity of a rectified stereo pair with BANet-2D on an OpenCL device.

inputs
  --left PATH, --right PATH  the rectified pair (any format OpenCV reads; same size,
                             at least 32x32 after --scale)
  --list PATH                many pairs: lines "left right output" (relative paths are
                             relative to the list's folder; '#' starts a comment);
                             progress on stderr
  --scale F                  resize both images by F (INTER_AREA) before the network,
                             e.g. 0.5 for half size; outputs have the resized size and
                             disparities are in its pixels

outputs (at least one; parent folders are created)
  --output PATH              disparity: .pfm float pixels, .png KITTI 16-bit (value/256)
  --color PATH               colour-mapped disparity with a legend in pixels (PNG/JPEG)
  --color-range MIN:MAX      fixed range of --color (default: the disparity's range)
  --attention PATH           attention map A, 8-bit grey (255 = detail branch leads)
  --confidence PATH          confidence, 8-bit grey (255 = all probability within 4 px)
  --depth PATH               depth f*B/d as .pfm (d <= 0: +inf); needs --focal, --baseline
  --focal PX                 focal length in pixels of the input images (before --scale)
  --baseline B               stereo baseline (metres; depth comes out in its unit)

model and device
  --model PATH               BANet-2D safetensors (default: the shipped model,
                             models/banet2d.safetensors)
  --device SPEC              auto (default: BANET_DEVICE, else first GPU, else CPU), cpu,
                             gpu or PLATFORM:DEVICE as banet_devices lists them
  --precision P              fp32 (default); fp16-storage: half-precision tensors and
                             weights, fp32 arithmetic; fp16: half arithmetic too (needs
                             cl_khr_fp16: refused with exit code 5 on devices without it)
  --cache-dir DIR            keep compiled kernels in DIR (created if missing), so later
                             runs skip the OpenCL compiler; safe to delete

kernel configuration (default: auto, chosen from the device as banet_devices shows;
env BANET_CONFIG may change it; the configuration in use is printed at the start)
  --cb auto|4|8|16           channel block: the tensors' innermost dimension
  --storage S                auto, buffer (channel-blocked buffers) or image (RGBA
                             images, cb 4)
  --muladd auto|fma|mad      fma (exact) or mad (fastest; auto: fma where it is native)
  --tiles auto|cpu|gpu       work-item tiles and work-group sizes of a CPU or a GPU
  --config SPEC              overrides applied after the flags: gpu, cpu, or key=value
                             pairs, e.g. cb=4,storage=image,muladd=mad,tiles=gpu
                             (keys cb, storage, precision, muladd, tiles; docs/cli.md)

other
  --timings                  per-stage times of each pair on stderr ("n/a" where the
                             driver gives none), and where they come from
  --quiet                    only errors and warnings on stderr
  --help, --version

exit codes: 0 ok, 2 usage, 3 input/output file, 4 model, 5 device, 1 internal error
)";
}

}  // namespace banet::stereo
