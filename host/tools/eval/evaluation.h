// The evaluation loop of banet_eval: per pair, read the pair and its ground truth, run the
// network (and StereoSGBM), score both, write the error maps; then the totals.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eval/eval_options.h"
#include "eval/eval_pairs.h"
#include "eval/metrics.h"
#include "eval/progress.h"
#include "eval/sgbm_baseline.h"
#include "stereo/stereo_net.h"

namespace banet::eval {

struct MethodScore {
  ErrorCounts counts;
  Metrics metrics;
  double milliseconds = 0;  // the disparity computation of this pair
  double density = 100;     // % of pixels with an estimate before filling (SGBM only < 100)
};

struct PairScore {
  EvalPair pair;
  std::string stem;                      // error-map file names
  cv::Size size;                         // evaluated size (after --scale)
  GtFormat gt_format = GtFormat::kAuto;  // as read
  MethodScore banet;
  std::optional<MethodScore> sgbm;
};

// Over all pairs: pixel-weighted (the summed counts) and the mean of per-pair values.
struct MethodTotals {
  Metrics pixel_weighted;
  Metrics mean_of_pairs;
  double mean_milliseconds = 0;
  double mean_density = 100;
};

struct RunInfo {
  std::string model;
  bool untrained_fixture = false;
  std::string device;
  std::string config;  // the kernel configuration in use (StereoNet::configDescription)
  SgbmParameters sgbm;
};

struct EvalRun {
  RunInfo info;
  std::vector<PairScore> pairs;
  MethodTotals banet;
  std::optional<MethodTotals> sgbm;
};

// Scores every pair; the first failing pair stops the run (ToolError with its list line),
// so totals never silently cover a subset.
EvalRun evaluate(const EvalOptions& options, const std::vector<EvalPair>& pairs,
                 stereo::StereoNet& net, RunInfo info, Progress& progress);

// "EPE 1.23 px, D1 4.5 % (SGBM EPE 3.10 px, D1 12.0 %), 105 ms": the progress line.
std::string pairSummary(const PairScore& score);

}  // namespace banet::eval
