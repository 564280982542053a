// The OpenCV StereoSGBM baseline of banet_eval (docs/eval.md, "SGBM baseline"): the same
// parameters as bench/peers/cv_peers.py, on the grey pair, with its invalid pixels filled
// by the KITTI devkit's background interpolation before scoring.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace banet::eval {

// What cv::StereoSGBM::create gets. The last five are OpenCV's defaults, which
// cv_peers.py keeps too (no uniqueness or speckle filtering).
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
  const char* mode = "MODE_SGBM_3WAY";
};

struct SgbmResult {
  cv::Mat raw;              // CV_32FC1 px, NaN where SGBM gave no disparity
  cv::Mat filled;           // raw after fillInvalidDisparities
  double density = 0;       // % of pixels SGBM gave a disparity (before filling)
  double milliseconds = 0;  // StereoSGBM::compute only
};

// left, right: BGR8 of one size; converted to grey, disparity = SGBM's fixed-point / 16.
// An image no wider than min_disparity + num_disparities has no pixel SGBM can match: all
// invalid, density 0.
SgbmResult runSgbm(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const SgbmParameters& p);

// KITTI devkit's interpolateBackground on a CV_32FC1 map with NaN = invalid: per row, a
// run of invalid pixels between two valid ones takes the smaller of the two (the background
// side of an occlusion); a run touching the left or right border takes its one valid
// neighbour; then a row with nothing valid copies the nearest valid row (above on a tie;
// the devkit extends only the first and last valid rows). A map with no valid pixel stays
// NaN (scored as 0 px).
cv::Mat fillInvalidDisparities(const cv::Mat& disparity);

}  // namespace banet::eval
