#include "eval/evaluation.h"

#include <chrono>
#include <cmath>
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
                    stereo::StereoNet& net, SizeSet& warm_sizes) {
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
  if (o.attention) {
    // A run of its own, after the timed one: asking for the map changes what runs.
    score.attention.emplace();
    score.attention->add(net.compute(images, false, true).attention);
  }

  cv::Mat sgbm_filled;
  if (o.sgbm) {
    score.sgbm_trials = runSgbmTrials(images.left, images.right, gt_eval,
                                      sgbmConfigurationsFor(o, gt_eval), &sgbm_filled);
    score.sgbm_chosen = lowestEpe(score.sgbm_trials);
    score.sgbm = score.sgbm_trials[score.sgbm_chosen].score;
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

// Label without the numDisparities, which the ground-truth rule may vary by pair.
std::string candidateLabel(const SgbmParameters& p) {
  return "block " + std::to_string(p.block_size) + ", " + sgbmModeName(p.mode);
}

template <typename T, typename EpeOf>
int lowestEpeOf(const std::vector<T>& items, EpeOf epe_of) {
  int best = -1;
  for (size_t i = 0; i < items.size(); ++i) {
    const double epe = epe_of(items[i]);
    if (best < 0 || (std::isnan(epe_of(items[best])) && !std::isnan(epe)) ||
        epe < epe_of(items[best]))
      best = static_cast<int>(i);
  }
  return best;
}

}  // namespace

int lowestEpe(const std::vector<SgbmTrial>& trials) {
  return lowestEpeOf(trials, [](const SgbmTrial& t) { return t.score.metrics.epe; });
}

int lowestEpe(const std::vector<SgbmCandidateTotals>& candidates) {
  return lowestEpeOf(candidates, [](const SgbmCandidateTotals& c) { return c.pixel_weighted.epe; });
}

std::vector<SgbmCandidateTotals> sgbmCandidateTotals(const std::vector<PairScore>& pairs) {
  std::vector<SgbmCandidateTotals> totals;
  if (pairs.empty()) return totals;
  const size_t n = pairs.front().sgbm_trials.size();
  for (size_t i = 0; i < n; ++i) {
    SgbmCandidateTotals t;
    t.label = candidateLabel(pairs.front().sgbm_trials[i].parameters);
    ErrorCounts sum;
    for (const PairScore& p : pairs) {
      sum += p.sgbm_trials[i].score.counts;
      t.mean_density += p.sgbm_trials[i].score.density / static_cast<double>(pairs.size());
      t.pairs_won += p.sgbm_chosen == static_cast<int>(i);
    }
    t.pixel_weighted = metricsOf(sum);
    totals.push_back(t);
  }
  return totals;
}

std::vector<SgbmParameters> sgbmConfigurationsFor(const EvalOptions& o, const cv::Mat& gt) {
  if (o.sgbm_choice == SgbmChoice::kFixed)
    return {fixedSgbmParameters(o.sgbm_disparities > 0 ? o.sgbm_disparities : 192)};
  int disparities = o.sgbm_disparities;
  if (disparities == 0 && o.max_disparity > 0)
    disparities = disparitiesCovering(o.max_disparity * o.scale);
  if (disparities == 0) {
    double gt_max = std::nan("");
    for (int y = 0; y < gt.rows; ++y)
      for (int x = 0; x < gt.cols; ++x) {
        const float g = gt.at<float>(y, x);
        if (knownGroundTruth(g) && (std::isnan(gt_max) || g > gt_max)) gt_max = g;
      }
    disparities = disparitiesCovering(gt_max);
  }
  return standardSgbmCandidates(disparities);
}

std::vector<SgbmTrial> runSgbmTrials(const cv::Mat& left, const cv::Mat& right, const cv::Mat& gt,
                                     const std::vector<SgbmParameters>& configurations,
                                     cv::Mat* best_filled) {
  std::vector<SgbmTrial> trials;
  for (const SgbmParameters& p : configurations) {
    const SgbmResult sgbm = runSgbm(left, right, p);
    SgbmTrial trial{p, scoreOf(sgbm.filled, gt, sgbm.milliseconds)};
    trial.score.density = sgbm.density;
    trials.push_back(trial);
    // Keep only the best map so far: one map per pair, not one per configuration.
    if (best_filled != nullptr && lowestEpe(trials) == static_cast<int>(trials.size()) - 1)
      *best_filled = sgbm.filled;
  }
  return trials;
}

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
      run.pairs.push_back(scorePair(options, pairs[i], stems[i], net, warm_sizes));
    } catch (const stereo::ToolError& e) {
      progress.finish();
      throw stereo::ToolError(e.code(), pairLocation(options, pairs[i]) + e.what());
    }
    progress.pairDone(pairSummary(run.pairs.back()));
  }
  progress.finish();
  run.banet = totalsOf(run.pairs, false);
  if (options.attention) {
    run.attention.emplace();
    for (const PairScore& p : run.pairs) *run.attention += *p.attention;
  }
  if (!options.sgbm) return run;
  run.sgbm = totalsOf(run.pairs, true);
  if (!run.pairs.empty()) {
    const PairScore& last = run.pairs.back();
    run.info.sgbm = last.sgbm_trials[last.sgbm_chosen].parameters;
  }
  if (options.sgbm_choice == SgbmChoice::kAuto) {
    run.sgbm_candidates = sgbmCandidateTotals(run.pairs);
    run.sgbm_best_overall = lowestEpe(run.sgbm_candidates);
  }
  return run;
}

}  // namespace banet::eval
