#include "eval/eval_options.h"

#include <map>

#include "stereo/command_line.h"

namespace banet::eval {
namespace {

using stereo::OptionSetter;
using stereo::parseNumber;

std::string checkCombination(const EvalOptions& o) {
  if (!o.list.empty()) {
    if (!o.left.empty() || !o.right.empty() || !o.gt.empty())
      return "--list replaces --left, --right and --gt (each list line is \"left right gt\")";
  } else if (o.left.empty() || o.right.empty() || o.gt.empty()) {
    return "--left, --right and --gt are required (or --list)";
  }
  if (o.gt_scale != 1.0 && o.gt_format != GtFormat::kPng8 && o.gt_format != GtFormat::kAuto)
    return "--gt-scale applies to 8-bit PNG ground truth only (--gt-format png8 or auto)";
  return "";
}

}  // namespace

const char* gtFormatName(GtFormat format) {
  switch (format) {
    case GtFormat::kPfm:
      return "pfm";
    case GtFormat::kKitti:
      return "kitti";
    case GtFormat::kPng8:
      return "png8";
    case GtFormat::kAuto:
      break;
  }
  return "auto";
}

EvalParseResult parseEvalArguments(int argc, const char* const* argv) {
  EvalParseResult result;
  EvalOptions& o = result.options;
  auto path = [](std::string* field) {
    return OptionSetter([field](const std::string& v) {
      *field = v;
      return v.empty() ? std::string("needs a non-empty path") : std::string();
    });
  };
  const std::map<std::string, OptionSetter> valued = {
      {"--list", path(&o.list)},
      {"--left", path(&o.left)},
      {"--right", path(&o.right)},
      {"--gt", path(&o.gt)},
      {"--model", path(&o.model)},
      {"--cache-dir", path(&o.cache_dir)},
      {"--json", path(&o.json)},
      {"--error-map", path(&o.error_map)},
      {"--gt-format",
       [&o](const std::string& v) {
         for (GtFormat f : {GtFormat::kAuto, GtFormat::kPfm, GtFormat::kKitti, GtFormat::kPng8})
           if (v == gtFormatName(f)) {
             o.gt_format = f;
             return std::string();
           }
         return std::string("needs auto, pfm, kitti or png8");
       }},
      {"--gt-scale",
       [&o](const std::string& v) {
         if (!parseNumber(v, &o.gt_scale) || !(o.gt_scale > 0))
           return std::string("needs a number > 0");
         return std::string();
       }},
      {"--scale",
       [&o](const std::string& v) {
         // Evaluation only shrinks: enlarged images would score invented detail.
         if (!parseNumber(v, &o.scale) || !(o.scale > 0) || o.scale > 1)
           return std::string("needs a number in (0, 1]");
         return std::string();
       }},
      {"--sgbm-disparities",
       [&o](const std::string& v) {
         double n = 0;
         if (!parseNumber(v, &n) || n < 16 || n > 1024 || n != static_cast<int>(n) ||
             static_cast<int>(n) % 16 != 0)
           return std::string("needs a multiple of 16 in [16, 1024]");
         o.sgbm_disparities = static_cast<int>(n);
         return std::string();
       }},
      {"--device",
       [&o](const std::string& v) {
         const auto spec = stereo::parseDeviceSpec(v);
         if (!spec) return std::string("needs auto, cpu, gpu or PLATFORM:DEVICE (e.g. 0:1)");
         o.device = *spec;
         return std::string();
       }},
      {"--precision",
       [&o](const std::string& v) {
         const auto precision = stereo::parsePrecision(v);
         if (!precision) return std::string("needs ") + stereo::kPrecisionValues;
         o.precision = *precision;
         return std::string();
       }},
  };
  bool no_sgbm = false;
  const std::map<std::string, bool*> flags = {{"--no-sgbm", &no_sgbm}, {"--per-pair", &o.per_pair},
                                              {"--quiet", &o.quiet},   {"--help", &o.help},
                                              {"-h", &o.help},         {"--version", &o.version}};
  result.error = stereo::parseCommandLine(argc, argv, valued, flags);
  o.sgbm = !no_sgbm;
  if (result.error.empty() && !o.help && !o.version) result.error = checkCombination(o);
  return result;
}

std::string evalUsageText() {
  return R"(usage: banet_eval --list pairs.txt [options]
       banet_eval --left L --right R --gt G [options]

Scores BANet-2D (and OpenCV StereoSGBM as a baseline) against ground-truth disparity:
EPE, bad-1, bad-2, bad-3 and KITTI D1, as a table on stdout and optionally JSON.

inputs
  --list PATH             lines "left right gt" (relative paths are relative to the
                          list's folder; '#' starts a comment; blank lines are skipped)
  --left PATH, --right PATH, --gt PATH
                          a single pair and its ground truth
  --gt-format FMT         auto (default): .pfm -> pfm, 16-bit PNG -> kitti, 8-bit PNG ->
                          png8; pfm: float pixels; kitti: 16-bit PNG, value/256;
                          png8: 8-bit PNG, value/--gt-scale. 0, inf and NaN = unknown
  --gt-scale F            png8 values per pixel of disparity (default 1; Middlebury's
                          "disparity x 4" files: 4)
  --scale F               evaluate at F x the size, 0 < F <= 1 (e.g. 0.5): images
                          INTER_AREA, ground truth INTER_NEAREST with values x F

model and device
  --model PATH            BANet-2D safetensors (default: the shipped model,
                          models/banet2d.safetensors)
  --device SPEC           auto (default), cpu, gpu or PLATFORM:DEVICE (banet_devices)
  --precision P           fp32 (default); fp16-storage: half-precision tensors and
                          weights, fp32 arithmetic; fp16: half arithmetic too (needs
                          cl_khr_fp16, else exit code 5)
  --cache-dir DIR         keep compiled kernels in DIR (created if missing), so later
                          runs skip the OpenCL compiler; safe to delete

baseline
  --no-sgbm               skip the OpenCV StereoSGBM column
  --sgbm-disparities N    StereoSGBM numDisparities (default 192, a multiple of 16);
                          blockSize 5, P1 200, P2 800, MODE_SGBM_3WAY; its invalid pixels
                          are filled from the smaller valid row neighbour before scoring

outputs
  --per-pair              a table row per pair (default: the totals only)
  --json PATH             everything as JSON: options, model, device, per pair, totals
  --error-map DIR         per pair DIR/<stem>_error.png (|d - gt| in the KITTI log colour
                          map: blue within 3 px or 5 %, red beyond; black = unknown gt),
                          <stem>_sgbm_error.png with SGBM, <stem>_disp.png (disparity)
  --quiet                 no progress on stderr (errors and warnings still)
  --help, --version

metrics (over the pixels with known ground truth; error = |d - gt|)
  EPE mean error px; bad-N % with error > N px; D1 % with error > 3 px and > 5 % of gt.
  "all": pixel-weighted over every pair; "mean": the mean of the per-pair values.

example
  banet_eval --list data/kitti/pairs.txt --scale 0.5 --json eval.json --error-map err/

exit codes: 0 ok, 2 usage, 3 input/output file, 4 model, 5 device, 1 internal error
)";
}

}  // namespace banet::eval
