// Command line of banet_eval: parsing and checking into EvalOptions (docs/eval.md).
#pragma once

#include <string>

#include "banet/banet.h"
#include "stereo/options.h"

namespace banet::eval {

enum class GtFormat { kAuto, kPfm, kKitti, kPng8 };

// --sgbm: auto tries the standard configurations and keeps the best per pair; fixed is
// the single cv_peers.py configuration of earlier reports.
enum class SgbmChoice { kAuto, kFixed };

struct EvalOptions {
  std::string list;             // "left right gt" lines, or the single pair below
  std::string left, right, gt;  // a single pair
  GtFormat gt_format = GtFormat::kAuto;
  double gt_scale = 1.0;  // an 8-bit PNG's value / gt_scale = disparity in pixels
  double scale = 1.0;     // images and ground truth resized by this, (0, 1]
  std::string model;      // empty: the default model (stereo/model_path.h)
  stereo::DeviceSpec device;
  banet_precision precision = BANET_PRECISION_FP32;
  std::string cache_dir;  // --cache-dir: compiled kernels kept across runs
  bool sgbm = true;       // the OpenCV StereoSGBM baseline column
  SgbmChoice sgbm_choice = SgbmChoice::kAuto;
  int sgbm_disparities = 0;  // StereoSGBM's numDisparities (a multiple of 16); 0: by --sgbm
  double max_disparity = 0;  // --max-disp, px in the files as read; 0: not given
  std::string json;          // the JSON report, if given
  std::string error_map;     // folder of the error and disparity pictures, if given
  bool per_pair = false;     // a table row per pair, not only the totals
  bool attention = false;    // the attention map's histogram (an extra, untimed run a pair)
  bool quiet = false;        // no progress on stderr
  bool help = false;
  bool version = false;
};

struct EvalParseResult {
  EvalOptions options;
  std::string error;  // non-empty: a usage error (exit 2), one line naming the problem
};

// The grammar of host/tools/cli/command_line.h. Checks each value and the combination (--list or
// all of --left/--right/--gt); --help / --version skip the combination checks.
EvalParseResult parseEvalArguments(int argc, const char* const* argv);

std::string evalUsageText();

// "auto", "pfm", "kitti", "png8" (the --gt-format values).
const char* gtFormatName(GtFormat format);

// "auto", "fixed" (the --sgbm values).
const char* sgbmChoiceName(SgbmChoice choice);

}  // namespace banet::eval
