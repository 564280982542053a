// Disparity error metrics against ground truth (docs/eval.md, "Metrics"). Unknown ground
// truth (NaN, inf, <= 0) is skipped; error = |d - gt| over the known pixels:
//   EPE    mean error, px
//   bad-N  % of known pixels with error > N px (N = 1, 2, 3)
//   D1     % of known pixels with error > 3 px AND error > 5 % of gt (KITTI 2015)
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace banet::eval {

// Sums that add up over pairs, so totals are weighted by pixels.
struct ErrorCounts {
  std::int64_t valid = 0;  // pixels with known ground truth
  double error_sum = 0;    // sum of |d - gt|, px
  std::int64_t bad1 = 0, bad2 = 0, bad3 = 0, d1 = 0;

  ErrorCounts& operator+=(const ErrorCounts& other);
};

// The metrics as reported; NaN when no pixel is known.
struct Metrics {
  std::int64_t valid = 0;
  double epe = 0;                               // px
  double bad1 = 0, bad2 = 0, bad3 = 0, d1 = 0;  // percent of valid
};

// True where the ground truth is known: finite and > 0.
bool knownGroundTruth(float gt);

// disparity and gt: CV_32FC1 of one size. A non-finite estimate at a known pixel is
// scored as 0 px (it gave no disparity there).
ErrorCounts countErrors(const cv::Mat& disparity, const cv::Mat& gt);

Metrics metricsOf(const ErrorCounts& counts);

// The mean of each metric over the pairs that have known pixels (NaN if none has);
// `valid` is their total.
Metrics meanOfPairs(const std::vector<Metrics>& pairs);

}  // namespace banet::eval
