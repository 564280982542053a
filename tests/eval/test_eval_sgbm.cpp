// The SGBM fill rule (KITTI devkit background interpolation) and SGBM on a shifted texture.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eval/sgbm_baseline.h"

namespace banet::eval {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

cv::Mat rowOf(std::initializer_list<float> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32FC1);
  int x = 0;
  for (float v : values) m.at<float>(0, x++) = v;
  return m;
}

void expectRow(const cv::Mat& m, int y, std::initializer_list<float> want) {
  int x = 0;
  for (float v : want) EXPECT_EQ(m.at<float>(y, x++), v) << "at (" << x - 1 << ", " << y << ")";
}

TEST(EvalSgbmFill, InnerGapTakesTheSmallerNeighbourBordersTheirOne) {
  const cv::Mat filled = fillInvalidDisparities(rowOf({kNan, 5, kNan, kNan, 3, 8, kNan, 9, kNan}));
  expectRow(filled, 0, {5, 5, 3, 3, 3, 8, 8, 9, 9});
}

TEST(EvalSgbmFill, EmptyRowsCopyTheNearestValidRow) {
  cv::Mat m(5, 2, CV_32FC1, cv::Scalar(kNan));
  m.at<float>(1, 1) = 4;  // row 1 becomes 4 4
  m.at<float>(4, 0) = 7;  // row 4 becomes 7 7
  const cv::Mat filled = fillInvalidDisparities(m);
  expectRow(filled, 0, {4, 4});  // above the first valid row
  expectRow(filled, 2, {4, 4});  // one below row 1, two above row 4
  expectRow(filled, 3, {7, 7});  // nearer row 4
}

TEST(EvalSgbmFill, NothingValidStaysInvalid) {
  const cv::Mat filled = fillInvalidDisparities(rowOf({kNan, kNan}));
  EXPECT_TRUE(std::isnan(filled.at<float>(0, 0)));
}

// Random texture shifted by 6 px: SGBM finds the shift where it can match (x >= the
// disparity range), leaves the left border invalid, and the fill carries 6 px there.
TEST(EvalSgbm, FindsTheShiftOfATexture) {
  constexpr int kShift = 6;
  cv::Mat left(48, 96, CV_8UC3);
  cv::RNG rng(1);
  rng.fill(left, cv::RNG::UNIFORM, 0, 256);
  cv::Mat right(left.size(), left.type());
  // right(x) = left(x + shift): the left pixel x matches the right pixel x - shift.
  for (int x = 0; x < left.cols; ++x)
    left.col(std::min(x + kShift, left.cols - 1)).copyTo(right.col(x));
  SgbmParameters p;
  p.num_disparities = 16;
  const SgbmResult r = runSgbm(left, right, p);
  ASSERT_EQ(r.raw.size(), left.size());
  // OpenCV leaves x < numDisparities - 1 unmatched, so at most (96 - 15) / 96 = 84 % dense.
  EXPECT_GT(r.density, 50.0);
  EXPECT_LE(r.density, 100.0 * (96 - 15) / 96 + 1e-9);
  EXPECT_TRUE(std::isnan(r.raw.at<float>(24, 0)));
  int near_shift = 0;
  for (int y = 0; y < r.filled.rows; ++y)
    for (int x = 0; x < r.filled.cols; ++x)
      near_shift += std::abs(r.filled.at<float>(y, x) - kShift) <= 1.f;
  // Noise matches all but a few pixels at the image border and the block edges; 90 % is a
  // margin that a wrong scale (/16) or a broken fill would miss by far.
  EXPECT_GT(near_shift, 0.9 * r.filled.total());
}

// 96 px wide with the default 192 disparities: nothing to match, and no OpenCV abort.
TEST(EvalSgbm, ImageNarrowerThanTheRangeIsAllInvalid) {
  const cv::Mat image(40, 96, CV_8UC3, cv::Scalar(10, 20, 30));
  const SgbmResult r = runSgbm(image, image, SgbmParameters{});
  EXPECT_EQ(r.density, 0.0);
  EXPECT_TRUE(std::isnan(r.filled.at<float>(20, 50)));
}

}  // namespace
}  // namespace banet::eval
