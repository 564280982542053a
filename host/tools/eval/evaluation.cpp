#include "eval/evaluation.h"

#include <chrono>
#include <cstdio>
#include <set>
#include <utility>

#include "eval/error_map.h"
#include "eval/ground_truth.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"

namespace banet::eval {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

MethodScore scoreOf(const cv::Mat& disparity, const cv::Mat& gt, double ms) {
  MethodScore s;
  s.counts = countErrors(disparity, gt);
  s.metrics = metricsOf(s.counts);
  s.milliseconds = ms;
  return s;
}

// Sizes the network has already run at (their kernels are built, their tensors allocated).
using SizeSet = std::set<std::pair<int, int>>;

PairScore scorePair(const EvalOptions& o, const EvalPair& p, const std::string& stem,
                    const SgbmParameters& sgbm_parameters, stereo::StereoNet& net,
                    SizeSet& warm_sizes) {
  PairScore score;
  score.pair = p;
  score.stem = stem;
  // Files first, so a bad ground truth fails before the network runs.
  const stereo::StereoPair images = stereo::loadPair(p.left, p.right, o.scale);
  const GroundTruth gt = readGroundTruth(p.gt, o.gt_format, o.gt_scale);
  checkGroundTruthSize(gt.disparity, images.original, p.gt, p.left);
  const cv::Mat gt_eval = scaleGroundTruth(gt.disparity, images.left.size(), o.scale);
  score.size = images.left.size();
  score.gt_format = gt.format;

  // The first pair of each size runs once untimed: its time would otherwise be the one-off
  // kernel builds and allocations (seconds on PoCL), not the forward pass.
  if (warm_sizes.insert({images.left.cols, images.left.rows}).second)
    net.compute(images, false, false);
  const auto start = Clock::now();
  const stereo::StereoResult result = net.compute(images, false, false);
  score.banet = scoreOf(result.disparity, gt_eval, msSince(start));

  cv::Mat sgbm_filled;
  if (o.sgbm) {
    const SgbmResult sgbm = runSgbm(images.left, images.right, sgbm_parameters);
    score.sgbm = scoreOf(sgbm.filled, gt_eval, sgbm.milliseconds);
    score.sgbm->density = sgbm.density;
    sgbm_filled = sgbm.filled;
  }
  if (!o.error_map.empty())
    writeErrorMaps(o.error_map, stem, gt_eval, result.disparity, sgbm_filled);
  return score;
}

MethodTotals totalsOf(const std::vector<PairScore>& pairs, bool sgbm) {
  MethodTotals t;
  ErrorCounts sum;
  std::vector<Metrics> per_pair;
  double ms = 0, density = 0;
  for (const PairScore& p : pairs) {
    const MethodScore& s = sgbm ? *p.sgbm : p.banet;
    sum += s.counts;
    per_pair.push_back(s.metrics);
    ms += s.milliseconds;
    density += s.density;
  }
  t.pixel_weighted = metricsOf(sum);
  t.mean_of_pairs = meanOfPairs(per_pair);
  const double n = pairs.empty() ? 1.0 : static_cast<double>(pairs.size());
  t.mean_milliseconds = ms / n;
  t.mean_density = density / n;
  return t;
}

}  // namespace

std::string pairSummary(const PairScore& s) {
  char text[256];
  const Metrics& b = s.banet.metrics;
  int n =
      std::snprintf(text, sizeof text, "%s: EPE %.3f px, D1 %.2f %%", s.stem.c_str(), b.epe, b.d1);
  if (s.sgbm && n > 0 && n < static_cast<int>(sizeof text))
    n += std::snprintf(text + n, sizeof text - n, " (SGBM EPE %.3f px, D1 %.2f %%)",
                       s.sgbm->metrics.epe, s.sgbm->metrics.d1);
  if (n > 0 && n < static_cast<int>(sizeof text))
    std::snprintf(text + n, sizeof text - n, ", %.0f ms", s.banet.milliseconds);
  return text;
}

EvalRun evaluate(const EvalOptions& options, const std::vector<EvalPair>& pairs,
                 stereo::StereoNet& net, RunInfo info, Progress& progress) {
  EvalRun run;
  run.info = std::move(info);
  std::vector<std::string> lefts;
  for (const EvalPair& p : pairs) lefts.push_back(p.left);
  const std::vector<std::string> stems = uniqueStems(lefts);
  SizeSet warm_sizes;
  for (size_t i = 0; i < pairs.size(); ++i) {
    try {
      run.pairs.push_back(scorePair(options, pairs[i], stems[i], run.info.sgbm, net, warm_sizes));
    } catch (const stereo::ToolError& e) {
      progress.finish();
      throw stereo::ToolError(e.code(), pairLocation(options, pairs[i]) + e.what());
    }
    progress.pairDone(pairSummary(run.pairs.back()));
  }
  progress.finish();
  run.banet = totalsOf(run.pairs, false);
  if (options.sgbm) run.sgbm = totalsOf(run.pairs, true);
  return run;
}

}  // namespace banet::eval
