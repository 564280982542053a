// The error-map colours and the per-pair file-name stems.
#include <gtest/gtest.h>

#include <limits>

#include "eval/error_map.h"

namespace banet::eval {
namespace {

// KITTI devkit colours (RGB) of the bands the cases below fall into.
const cv::Vec3b kDarkBlue(149, 54, 49);  // n < 1/16, stored BGR
const cv::Vec3b kPale(248, 243, 224);    // 1/2 <= n < 1
const cv::Vec3b kOrange(97, 174, 253);   // 2 <= n < 4
const cv::Vec3b kDarkRed(38, 0, 165);    // n >= 16

TEST(EvalErrorMap, KittiLogColoursInUnitsOfTheD1Threshold) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat gt = (cv::Mat_<float>(1, 5) << 20.f, 100.f, 100.f, 10.f, nan);
  // errors: 0; 2 at gt 100 (n = min(2/3, 2/5) = 0.4); 8 at gt 100
  // (n = min(8/3, 8/5) = 1.6); 60 at gt 10 (n = 20); unknown gt
  cv::Mat d = (cv::Mat_<float>(1, 5) << 20.f, 102.f, 92.f, 70.f, 5.f);
  const cv::Mat c = errorColors(d, gt);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), kDarkBlue);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), cv::Vec3b(233, 217, 171));  // [1/4, 1/2)
  EXPECT_EQ(c.at<cv::Vec3b>(0, 2), cv::Vec3b(144, 224, 254));  // [1, 2): a D1 outlier
  EXPECT_EQ(c.at<cv::Vec3b>(0, 3), kDarkRed);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 4), cv::Vec3b(0, 0, 0));
  // Band edges: n = 1/2 exactly is pale (bands are [lo, hi)); 2 px at gt 40 is n = 2/3, pale.
  cv::Mat gt2 = (cv::Mat_<float>(1, 3) << 30.f, 40.f, 10.f);
  cv::Mat d2 = (cv::Mat_<float>(1, 3) << 31.5f, 42.f, 16.f);  // n = 0.5, 2/3, min(2, 12) = 2
  const cv::Mat c2 = errorColors(d2, gt2);
  EXPECT_EQ(c2.at<cv::Vec3b>(0, 0), kPale);
  EXPECT_EQ(c2.at<cv::Vec3b>(0, 1), kPale);
  EXPECT_EQ(c2.at<cv::Vec3b>(0, 2), kOrange);
}

TEST(EvalErrorMap, StemsAreUniquePerPair) {
  EXPECT_EQ(uniqueStems({"k/000000_10.png", "k/000001_10.png"}),
            (std::vector<std::string>{"000000_10", "000001_10"}));
  EXPECT_EQ(uniqueStems({"mb/Adirondack/im0.png", "mb/Piano/im0.png", "x/Piano/im0.png"}),
            (std::vector<std::string>{"Adirondack_im0", "2_im0", "3_im0"}));
}

}  // namespace
}  // namespace banet::eval
