#include "eval/eval_options.h"

#include "cli/command_line.h"

namespace banet::eval {
namespace {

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

constexpr const char* kDescription =
    "usage: banet_eval --list pairs.txt [options]\n"
    "       banet_eval --left L --right R --gt G [options]\n\n"
    "Scores BANet (2-D or 3-D: the model file's network; OpenCV StereoSGBM as a baseline)\n"
    "against ground-truth disparity:\n"
    "EPE, bad-1, bad-2, bad-3 and KITTI D1, as a table on stdout and optionally JSON.";
constexpr const char* kFooter =
    "metrics (over the pixels with known ground truth; error = |d - gt|)\n"
    "  EPE mean error px; bad-N % with error > N px; D1 % with error > 3 px and > 5 % of gt.\n"
    "  \"all\": pixel-weighted over every pair; \"mean\": the mean of the per-pair values.\n\n"
    "example\n"
    "  banet_eval --list data/kitti/pairs.txt --scale 0.5 --json eval.json --error-map err/\n\n"
    "exit codes: 0 ok, 2 usage, 3 input/output file, 4 model, 5 device, 1 internal error";

// Every option of banet_eval, stored into `o`, with its help.
void defineOptions(CLI::App& app, EvalOptions& o) {
  cli::configure(app, kDescription, kFooter);
  app.option_defaults()->group("inputs");
  cli::addPath(app, "--list", &o.list,
               "lines \"left right gt\" (relative paths are relative to the\n"
               "list's folder; '#' starts a comment; blank lines are skipped)");
  cli::addPath(app, "--left", &o.left, "a single pair's left image (with --right and --gt)");
  cli::addPath(app, "--right", &o.right, "its right image");
  cli::addPath(app, "--gt", &o.gt, "its ground-truth disparity");
  std::vector<std::pair<std::string, GtFormat>> gt_formats;
  for (GtFormat f : {GtFormat::kAuto, GtFormat::kPfm, GtFormat::kKitti, GtFormat::kPng8})
    gt_formats.emplace_back(gtFormatName(f), f);
  cli::addChoice(app, "--gt-format", &o.gt_format, gt_formats,
                 "auto (default): .pfm -> pfm, 16-bit PNG -> kitti, 8-bit PNG ->\n"
                 "png8; pfm: float pixels; kitti: 16-bit PNG, value/256;\n"
                 "png8: 8-bit PNG, value/--gt-scale. 0, inf and NaN = unknown");
  auto gt_scale = [&o](const std::string& v) {
    if (!cli::parseNumber(v, &o.gt_scale) || !(o.gt_scale > 0))
      return std::string("needs a number > 0");
    return std::string();
  };
  cli::addValue(app, "--gt-scale", "F", gt_scale,
                "png8 values per pixel of disparity (default 1; Middlebury's\n"
                "\"disparity x 4\" files: 4)");
  auto scale = [&o](const std::string& v) {
    // Evaluation only shrinks: enlarged images would score invented detail.
    if (!cli::parseNumber(v, &o.scale) || !(o.scale > 0) || o.scale > 1)
      return std::string("needs a number in (0, 1]");
    return std::string();
  };
  cli::addValue(app, "--scale", "F", scale,
                "evaluate at F x the size, 0 < F <= 1 (default 1): images\n"
                "INTER_AREA, ground truth INTER_NEAREST with values x F");

  app.option_defaults()->group("model and device");
  cli::addPath(app, "--model", &o.model,
               "BANet-2D or BANet-3D safetensors (default: the shipped\n"
               "model, models/banet2d.safetensors)");
  cli::addValue(
      app, "--device", "SPEC",
      [&o](const std::string& v) { return stereo::storeDeviceSpec(v, &o.device); },
      "auto (default), cpu, gpu or PLATFORM:DEVICE (banet_devices)");
  cli::addChoice(app, "--precision", &o.precision, stereo::precisionChoices(),
                 "fp32 (default); fp16-storage: half-precision tensors and\n"
                 "weights, fp32 arithmetic; fp16: half arithmetic too (needs\n"
                 "cl_khr_fp16, else exit code 5)");
  cli::addPath(app, "--cache-dir", &o.cache_dir,
               "keep compiled kernels in DIR (created if missing), so later\n"
               "runs skip the OpenCL compiler; safe to delete",
               "DIR");

  app.option_defaults()->group("baseline");
  app.add_flag_callback(
      "--no-sgbm", [&o] { o.sgbm = false; }, "skip the OpenCV StereoSGBM column");
  cli::addChoice(app, "--sgbm", &o.sgbm_choice,
                 {{"auto", SgbmChoice::kAuto}, {"fixed", SgbmChoice::kFixed}},
                 "auto (default): per pair, the lowest-EPE of blocks 3/5/7 x\n"
                 "MODE_SGBM/HH on colour, P1 8*3*b^2, P2 32*3*b^2, uniqueness 10,\n"
                 "speckle 100/2, numDisparities from --max-disp or the gt's\n"
                 "maximum (the next multiple of 16 above it); every one tried is\n"
                 "reported. fixed: grey, 192 disparities, blockSize 5, P1 200,\n"
                 "P2 800, MODE_SGBM_3WAY. Both: invalid pixels are filled from the\n"
                 "smaller valid row neighbour before scoring");
  auto disparities = [&o](const std::string& v) {
    double n = 0;
    if (!cli::parseNumber(v, &n) || n < 16 || n > 1024 || n != static_cast<int>(n) ||
        static_cast<int>(n) % 16 != 0)
      return std::string("needs a multiple of 16 in [16, 1024]");
    o.sgbm_disparities = static_cast<int>(n);
    return std::string();
  };
  cli::addValue(app, "--sgbm-disparities", "N", disparities,
                "StereoSGBM numDisparities, a multiple of 16, for either --sgbm\n"
                "(default: fixed 192; auto by --max-disp or the ground truth)");
  auto max_disparity = [&o](const std::string& v) {
    if (!cli::parseNumber(v, &o.max_disparity) || !(o.max_disparity > 0) || o.max_disparity > 4096)
      return std::string("needs a number in (0, 4096]");
    return std::string();
  };
  cli::addValue(app, "--max-disp", "D", max_disparity,
                "the largest disparity of the pairs, px as read (x --scale like\n"
                "the ground truth): --sgbm auto searches up to it");

  app.option_defaults()->group("outputs");
  app.add_flag("--per-pair", o.per_pair, "a table row per pair (default: the totals only)");
  app.add_flag("--attention", o.attention,
               "the histogram of the network's attention map A per pair and in all\n"
               "(A near 1: the detail branch, near 0: the smooth one); one more\n"
               "run a pair, untimed");
  cli::addPath(app, "--json", &o.json,
               "everything as JSON: options, model, device, per pair, totals");
  cli::addPath(app, "--error-map", &o.error_map,
               "per pair DIR/<stem>_error.png (|d - gt| in the KITTI log colour\n"
               "map: blue within 3 px or 5 %, red beyond; black = unknown gt),\n"
               "<stem>_sgbm_error.png with SGBM, <stem>_disp.png (disparity)",
               "DIR");
  app.add_flag("--quiet", o.quiet, "no progress on stderr (errors and warnings still)");
  app.add_flag("-h,--help", o.help, "this help");
  app.add_flag("--version", o.version, "the versions of banet_eval and libbanet");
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

const char* sgbmChoiceName(SgbmChoice choice) {
  return choice == SgbmChoice::kFixed ? "fixed" : "auto";
}

EvalParseResult parseEvalArguments(int argc, const char* const* argv) {
  EvalParseResult result;
  CLI::App app;
  defineOptions(app, result.options);
  result.error = cli::parse(app, argc, argv);
  const EvalOptions& o = result.options;
  if (result.error.empty() && !o.help && !o.version) result.error = checkCombination(o);
  return result;
}

std::string evalUsageText() {
  EvalOptions unused;
  CLI::App app;
  defineOptions(app, unused);
  return app.help();
}

}  // namespace banet::eval
