// The OpenCV StereoSGBM baseline of banet_eval (docs/accuracy.md, docs/eval.md, "SGBM
// baseline"): the standard configurations `--sgbm auto` tries, the fixed one of
// bench/peers/cv_peers.py, and the fill of their invalid pixels before scoring.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace banet::eval {

enum class SgbmMode { kSgbm, kHH, kSgbm3Way };

// "SGBM", "HH", "SGBM_3WAY" (OpenCV's MODE_ names without the prefix).
const char* sgbmModeName(SgbmMode mode);

// What cv::StereoSGBM::create gets, and whether it sees colour or grey. The defaults are
// the fixed configuration (`--sgbm fixed`, cv_peers.py): grey, 192 disparities, block 5,
// no uniqueness or speckle filtering.
struct SgbmParameters {
  int min_disparity = 0;
  int num_disparities = 192;
  int block_size = 5;
  int p1 = 8 * 5 * 5;   // 8 * blockSize^2 (cv_peers: 8 * 25)
  int p2 = 32 * 5 * 5;  // 32 * blockSize^2
  int disp12_max_diff = 0;
  int pre_filter_cap = 0;
  int uniqueness_ratio = 0;
  int speckle_window_size = 0;
  int speckle_range = 0;
  SgbmMode mode = SgbmMode::kSgbm3Way;
  bool colour_input = false;  // false: cv::COLOR_BGR2GRAY first
};

// The fixed configuration with `num_disparities`.
SgbmParameters fixedSgbmParameters(int num_disparities);

// The six configurations `--sgbm auto` tries, blocks 3, 5, 7 x modes SGBM, HH, in that
// order: colour input, P1 = 8 * 3 * b^2, P2 = 32 * 3 * b^2, uniqueness 10, speckle window
// 100 / range 2; disp12MaxDiff 1 and preFilterCap 63 as in OpenCV's stereo_match.cpp sample.
std::vector<SgbmParameters> standardSgbmCandidates(int num_disparities);

// The numDisparities that searches up to `max_disparity` px: the smallest multiple of 16
// above it (so the maximum itself is in range), at least 16 and at most 1024.
int disparitiesCovering(double max_disparity);

// "block 3, HH, 112 disparities"
std::string sgbmLabel(const SgbmParameters& p);

struct SgbmResult {
  cv::Mat raw;              // CV_32FC1 px, NaN where SGBM gave no disparity
  cv::Mat filled;           // raw after fillInvalidDisparities
  double density = 0;       // % of pixels SGBM gave a disparity (before filling)
  double milliseconds = 0;  // StereoSGBM::compute only
};

// left, right: BGR8 of one size (grey first unless p.colour_input); disparity = SGBM's
// fixed-point / 16. An image no wider than min_disparity + num_disparities has no pixel
// SGBM can match: all invalid, density 0.
SgbmResult runSgbm(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const SgbmParameters& p);

// KITTI devkit's interpolateBackground on a CV_32FC1 map with NaN = invalid: per row, a
// run of invalid pixels between two valid ones takes the smaller of the two (the background
// side of an occlusion); a run touching the left or right border takes its one valid
// neighbour; then a row with nothing valid copies the nearest valid row (above on a tie;
// the devkit extends only the first and last valid rows). A map with no valid pixel stays
// NaN (scored as 0 px).
cv::Mat fillInvalidDisparities(const cv::Mat& disparity);

}  // namespace banet::eval
