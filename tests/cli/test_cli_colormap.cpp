// Colour map and legend of banet_stereo's --color picture.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "stereo/colormap.h"

namespace banet::stereo {
namespace {

cv::Mat ramp(int w, int h, float lo, float hi) {
  cv::Mat m(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<float>(y, x) = lo + (hi - lo) * x / (w - 1);
  return m;
}

cv::Vec3b turbo(int level) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(level)), colored;
  cv::applyColorMap(one, colored, cv::COLORMAP_TURBO);
  return colored.at<cv::Vec3b>(0, 0);
}

TEST(CliColorMap, AutoRangeIsRoundedOutAndSkipsNonFinite) {
  cv::Mat d = ramp(10, 3, 2.4f, 57.2f);
  d.at<float>(1, 1) = std::numeric_limits<float>::infinity();
  d.at<float>(1, 2) = NAN;
  const ColorRange r = autoRange(d);
  EXPECT_EQ(r.lo, 2.f);
  EXPECT_EQ(r.hi, 58.f);
  const ColorRange flat = autoRange(cv::Mat(4, 4, CV_32FC1, cv::Scalar(7)));
  EXPECT_EQ(flat.lo, 7.f);
  EXPECT_EQ(flat.hi, 8.f);
}

TEST(CliColorMap, EndsOfTheRangeGetTheEndColoursNonFiniteIsBlack) {
  cv::Mat d = ramp(9, 2, 0.f, 8.f);
  d.at<float>(1, 4) = NAN;
  d.at<float>(1, 0) = -100.f;  // clamped to lo
  const cv::Mat c = colorize(d, {0.f, 8.f});
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), turbo(0));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 8), turbo(255));
  EXPECT_EQ(c.at<cv::Vec3b>(1, 0), turbo(0));
  EXPECT_EQ(c.at<cv::Vec3b>(1, 4), cv::Vec3b(0, 0, 0));
}

TEST(CliColorMap, TicksAreRoundAndInsideTheRange) {
  const std::vector<double> a = legendTicks({0.f, 130.f}, 6);
  EXPECT_EQ(a, (std::vector<double>{0, 50, 100}));
  const std::vector<double> b = legendTicks({3.f, 17.f}, 6);
  EXPECT_EQ(b, (std::vector<double>{5, 10, 15}));
  const std::vector<double> c = legendTicks({0.f, 1.f}, 6);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_NEAR(c[5], 1.0, 1e-12);
  for (const ColorRange r : {ColorRange{-3.f, 250.f}, ColorRange{0.2f, 0.9f}}) {
    const auto t = legendTicks(r, 5);
    EXPECT_GE(t.size(), 2u);
    EXPECT_LE(t.size(), 5u);
    for (double v : t) EXPECT_TRUE(v >= r.lo - 1e-9 && v <= r.hi + 1e-9) << v;
  }
}

TEST(CliColorMap, LegendAddsAColumnAndKeepsTheMap) {
  const cv::Mat d = ramp(200, 120, 0.f, 40.f);
  const cv::Mat map = colorize(d, {0.f, 40.f});
  const cv::Mat pic = withLegend(map, {0.f, 40.f}, "disparity, px");
  ASSERT_EQ(pic.type(), CV_8UC3);
  EXPECT_GT(pic.cols, map.cols + 20);
  EXPECT_GE(pic.rows, map.rows);
  EXPECT_EQ(cv::norm(pic(cv::Rect(0, 0, map.cols, map.rows)), map, cv::NORM_INF), 0);
  // The bar holds both end colours of the map.
  const cv::Mat column = pic(cv::Rect(map.cols, 0, pic.cols - map.cols, pic.rows));
  const cv::Vec3b lo = turbo(0), hi = turbo(255);
  bool has_lo = false, has_hi = false;
  for (int y = 0; y < column.rows; ++y)
    for (int x = 0; x < column.cols; ++x) {
      has_lo |= column.at<cv::Vec3b>(y, x) == lo;
      has_hi |= column.at<cv::Vec3b>(y, x) == hi;
    }
  EXPECT_TRUE(has_lo && has_hi);
}

TEST(CliColorMap, ShortPicturesGrowSoTheLegendFits) {
  const cv::Mat map = colorize(ramp(96, 40, 0.f, 1.f), {0.f, 1.f});
  const cv::Mat pic = withLegend(map, {0.f, 1.f}, "disparity, px");
  EXPECT_GT(pic.rows, 40);
}

}  // namespace
}  // namespace banet::stereo
