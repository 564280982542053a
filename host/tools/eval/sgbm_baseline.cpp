#include "eval/sgbm_baseline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace banet::eval {
namespace {

bool valid(float d) {
  return !std::isnan(d);
}

void fillRow(float* d, int n) {
  int first = -1, last = -1;
  for (int x = 0; x < n; ++x) {
    if (!valid(d[x])) continue;
    // Inner gap (last, x): both ends are valid, take the smaller disparity.
    if (last >= 0 && x - last > 1) std::fill(d + last + 1, d + x, std::min(d[last], d[x]));
    if (first < 0) first = x;
    last = x;
  }
  if (first < 0) return;  // nothing valid: left to the column pass
  std::fill(d, d + first, d[first]);
  std::fill(d + last + 1, d + n, d[last]);
}

int openCvMode(SgbmMode mode) {
  switch (mode) {
    case SgbmMode::kSgbm:
      return cv::StereoSGBM::MODE_SGBM;
    case SgbmMode::kHH:
      return cv::StereoSGBM::MODE_HH;
    case SgbmMode::kSgbm3Way:
      break;
  }
  return cv::StereoSGBM::MODE_SGBM_3WAY;
}

}  // namespace

cv::Mat fillInvalidDisparities(const cv::Mat& disparity) {
  CV_Assert(disparity.type() == CV_32FC1);
  cv::Mat filled = disparity.clone();
  for (int y = 0; y < filled.rows; ++y) fillRow(filled.ptr<float>(y), filled.cols);
  // After the row pass a row is either all valid or all invalid. The devkit's column pass
  // extends the first and last valid rows up and down; an empty row between valid rows
  // (which it leaves invalid) copies the nearest valid row too, the one above on a tie.
  std::vector<int> valid_rows;
  for (int y = 0; y < filled.rows; ++y)
    if (filled.cols > 0 && valid(filled.at<float>(y, 0))) valid_rows.push_back(y);
  if (valid_rows.empty()) return filled;
  size_t next = 0;  // the first valid row at or below y
  for (int y = 0; y < filled.rows; ++y) {
    while (next < valid_rows.size() && valid_rows[next] < y) ++next;
    if (next < valid_rows.size() && valid_rows[next] == y) continue;
    const int below = next < valid_rows.size() ? valid_rows[next] : -1;
    const int above = next > 0 ? valid_rows[next - 1] : -1;
    const int source = above < 0 ? below : below < 0 || y - above <= below - y ? above : below;
    filled.row(source).copyTo(filled.row(y));
  }
  return filled;
}

const char* sgbmModeName(SgbmMode mode) {
  switch (mode) {
    case SgbmMode::kSgbm:
      return "SGBM";
    case SgbmMode::kHH:
      return "HH";
    case SgbmMode::kSgbm3Way:
      break;
  }
  return "SGBM_3WAY";
}

SgbmParameters fixedSgbmParameters(int num_disparities) {
  SgbmParameters p;
  p.num_disparities = num_disparities;
  return p;
}

std::vector<SgbmParameters> standardSgbmCandidates(int num_disparities) {
  std::vector<SgbmParameters> candidates;
  for (int block : {3, 5, 7})
    for (SgbmMode mode : {SgbmMode::kSgbm, SgbmMode::kHH}) {
      SgbmParameters p;
      p.num_disparities = num_disparities;
      p.block_size = block;
      p.p1 = 8 * 3 * block * block;  // 3: colour channels
      p.p2 = 32 * 3 * block * block;
      p.disp12_max_diff = 1;
      p.pre_filter_cap = 63;
      p.uniqueness_ratio = 10;
      p.speckle_window_size = 100;
      p.speckle_range = 2;
      p.mode = mode;
      p.colour_input = true;
      candidates.push_back(p);
    }
  return candidates;
}

int disparitiesCovering(double max_disparity) {
  if (!(max_disparity >= 0)) return 16;  // NaN: no known pixel to size the range by
  const double above = std::floor(max_disparity / 16.0) * 16.0 + 16.0;
  return static_cast<int>(std::min(above, 1024.0));
}

std::string sgbmLabel(const SgbmParameters& p) {
  return "block " + std::to_string(p.block_size) + ", " + sgbmModeName(p.mode) + ", " +
         std::to_string(p.num_disparities) + " disparities";
}

SgbmResult runSgbm(const cv::Mat& left_bgr, const cv::Mat& right_bgr, const SgbmParameters& p) {
  cv::Mat left = left_bgr, right = right_bgr;
  if (!p.colour_input) {
    cv::cvtColor(left_bgr, left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right_bgr, right, cv::COLOR_BGR2GRAY);
  }
  const auto sgbm =
      cv::StereoSGBM::create(p.min_disparity, p.num_disparities, p.block_size, p.p1, p.p2,
                             p.disp12_max_diff, p.pre_filter_cap, p.uniqueness_ratio,
                             p.speckle_window_size, p.speckle_range, openCvMode(p.mode));
  cv::Mat fixed_point;  // CV_16S, disparity * 16; (min_disparity - 1) * 16 where invalid
  SgbmResult result;
  const auto start = std::chrono::steady_clock::now();
  if (left.cols > p.min_disparity + p.num_disparities)
    sgbm->compute(left, right, fixed_point);
  else  // no column has the whole range to search (OpenCV 4.6 aborts on such an image)
    fixed_point = cv::Mat(left.size(), CV_16S, cv::Scalar((p.min_disparity - 1) * 16));
  result.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  result.raw.create(fixed_point.size(), CV_32FC1);
  const std::int16_t invalid_below = static_cast<std::int16_t>(p.min_disparity * 16);
  std::int64_t valid_count = 0;
  for (int y = 0; y < fixed_point.rows; ++y) {
    const auto* s = fixed_point.ptr<std::int16_t>(y);
    float* d = result.raw.ptr<float>(y);
    for (int x = 0; x < fixed_point.cols; ++x) {
      const bool ok = s[x] >= invalid_below;
      d[x] = ok ? s[x] / 16.f : std::numeric_limits<float>::quiet_NaN();
      valid_count += ok;
    }
  }
  result.density =
      100.0 * static_cast<double>(valid_count) / std::max<size_t>(1, result.raw.total());
  result.filled = fillInvalidDisparities(result.raw);
  return result;
}

}  // namespace banet::eval
