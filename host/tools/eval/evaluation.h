// The evaluation loop of banet_eval: per pair, read the pair and its ground truth, run the
// network (and StereoSGBM), score both, write the error maps; then the totals.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eval/attention_histogram.h"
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

// One StereoSGBM configuration run on one pair.
struct SgbmTrial {
  SgbmParameters parameters;
  MethodScore score;  // density: before filling
};

struct PairScore {
  EvalPair pair;
  std::string stem;                      // error-map file names
  cv::Size size;                         // evaluated size (after --scale)
  GtFormat gt_format = GtFormat::kAuto;  // as read
  MethodScore banet;
  std::optional<MethodScore> sgbm;     // the chosen configuration's (sgbm_trials[sgbm_chosen])
  std::vector<SgbmTrial> sgbm_trials;  // every configuration run, in the order tried
  int sgbm_chosen = -1;
  std::optional<AttentionHistogram> attention;  // --attention
};

// Over all pairs: pixel-weighted (the summed counts) and the mean of per-pair values.
struct MethodTotals {
  Metrics pixel_weighted;
  Metrics mean_of_pairs;
  double mean_milliseconds = 0;
  double mean_density = 100;
};

// One of the configurations --sgbm auto tries (the same block and mode on every pair; the
// numDisparities may differ by pair), over all pairs.
struct SgbmCandidateTotals {
  std::string label;  // "block 3, HH"
  Metrics pixel_weighted;
  double mean_density = 0;
  int pairs_won = 0;  // pairs where it was the chosen one
};

struct RunInfo {
  std::string model;
  bool untrained_fixture = false;
  std::string device;
  std::string network = "BANet-2D";  // what the model file holds (StereoNet::networkName)
  std::string config;   // the kernel configuration in use (StereoNet::configDescription)
  SgbmParameters sgbm;  // evaluate() sets it: the chosen configuration of the last pair
};

struct EvalRun {
  RunInfo info;
  std::vector<PairScore> pairs;
  MethodTotals banet;
  std::optional<MethodTotals> sgbm;                  // over each pair's chosen configuration
  std::vector<SgbmCandidateTotals> sgbm_candidates;  // --sgbm auto only
  int sgbm_best_overall = -1;                        // lowest pixel-weighted EPE of sgbm_candidates
  std::optional<AttentionHistogram> attention;       // --attention: over every pair's pixels
};

// The trial with the lowest EPE (the first on a tie); a NaN EPE (no known pixel) never
// wins over a number. -1 for no trials.
int lowestEpe(const std::vector<SgbmTrial>& trials);
int lowestEpe(const std::vector<SgbmCandidateTotals>& candidates);

// Each configuration's totals over the pairs (their trials are in one order: the ones
// sgbmConfigurationsFor gives), with the pairs on which it was chosen.
std::vector<SgbmCandidateTotals> sgbmCandidateTotals(const std::vector<PairScore>& pairs);

// The configurations to try on a pair whose ground truth at the evaluated size is `gt`:
// numDisparities from --sgbm-disparities, else (auto) --max-disp x --scale or the gt's
// largest known value, covered by disparitiesCovering; fixed: 192.
std::vector<SgbmParameters> sgbmConfigurationsFor(const EvalOptions& options, const cv::Mat& gt);

// Runs every configuration on the pair and scores it against `gt`; `best_filled` gets the
// lowest-EPE one's filled map (for the error map). Returns the trials, in order.
std::vector<SgbmTrial> runSgbmTrials(const cv::Mat& left, const cv::Mat& right, const cv::Mat& gt,
                                     const std::vector<SgbmParameters>& configurations,
                                     cv::Mat* best_filled);

// Scores every pair; the first failing pair stops the run (ToolError with its list line),
// so totals never silently cover a subset.
EvalRun evaluate(const EvalOptions& options, const std::vector<EvalPair>& pairs,
                 stereo::StereoNet& net, RunInfo info, Progress& progress);

// "EPE 1.23 px, D1 4.5 % (SGBM EPE 3.10 px, D1 12.0 %), 105 ms": the progress line.
std::string pairSummary(const PairScore& score);

}  // namespace banet::eval
