// Ground-truth readers (PFM, KITTI 16-bit, 8-bit with --gt-scale) and the --scale rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "cli_test_paths.h"
#include "eval/ground_truth.h"
#include "stereo/exit_codes.h"
#include "stereo/pfm.h"

namespace banet::eval {
namespace {

using stereo::tempPath;
const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

void expectUnknown(const cv::Mat& gt, int y, int x) {
  EXPECT_TRUE(std::isnan(gt.at<float>(y, x))) << "(" << x << ", " << y << ")";
}

TEST(EvalGroundTruth, PfmZeroInfNanAreUnknown) {
  cv::Mat pfm = (cv::Mat_<float>(2, 3) << 0.f, kInf, kNan, 1.25f, 7.5f, -2.f);
  const std::string path = tempPath("gt/a.pfm");
  stereo::writePfm(path, pfm);
  const GroundTruth gt = readGroundTruth(path, GtFormat::kAuto, 1.0);
  EXPECT_EQ(gt.format, GtFormat::kPfm);
  ASSERT_EQ(gt.disparity.size(), cv::Size(3, 2));
  for (int x = 0; x < 3; ++x) expectUnknown(gt.disparity, 0, x);
  EXPECT_EQ(gt.disparity.at<float>(1, 0), 1.25f);
  EXPECT_EQ(gt.disparity.at<float>(1, 1), 7.5f);
  expectUnknown(gt.disparity, 1, 2);
}

TEST(EvalGroundTruth, KittiIsValueOver256ZeroUnknown) {
  cv::Mat png = (cv::Mat_<std::uint16_t>(1, 3) << 0, 256 * 40 + 128, 65535);
  const std::string path = tempPath("gt/k.png");
  ASSERT_TRUE(cv::imwrite(path, png));
  for (GtFormat f : {GtFormat::kAuto, GtFormat::kKitti}) {
    const GroundTruth gt = readGroundTruth(path, f, 1.0);
    EXPECT_EQ(gt.format, GtFormat::kKitti);
    expectUnknown(gt.disparity, 0, 0);
    EXPECT_EQ(gt.disparity.at<float>(0, 1), 40.5f);  // a multiple of 1/256: exact in float
    EXPECT_EQ(gt.disparity.at<float>(0, 2), 65535.f / 256.f);
  }
}

TEST(EvalGroundTruth, Png8DividesByGtScale) {
  cv::Mat png = (cv::Mat_<std::uint8_t>(1, 3) << 0, 6, 255);
  const std::string path = tempPath("gt/m.png");
  ASSERT_TRUE(cv::imwrite(path, png));
  const GroundTruth x1 = readGroundTruth(path, GtFormat::kAuto, 1.0);
  EXPECT_EQ(x1.format, GtFormat::kPng8);
  expectUnknown(x1.disparity, 0, 0);
  EXPECT_EQ(x1.disparity.at<float>(0, 2), 255.f);
  const GroundTruth x4 = readGroundTruth(path, GtFormat::kPng8, 4.0);
  EXPECT_EQ(x4.disparity.at<float>(0, 1), 1.5f);  // quarters are exact in float
  EXPECT_EQ(x4.disparity.at<float>(0, 2), 63.75f);
}

TEST(EvalGroundTruth, WrongFormatAndMissingFileAreInputErrors) {
  cv::Mat png8(2, 2, CV_8UC1, cv::Scalar(3));
  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(1, 2, 3));
  const std::string grey = tempPath("gt/g.png"), rgb = tempPath("gt/c.png");
  ASSERT_TRUE(cv::imwrite(grey, png8));
  ASSERT_TRUE(cv::imwrite(rgb, colour));
  const std::vector<std::tuple<std::string, GtFormat, std::string>> cases = {
      {grey, GtFormat::kKitti, "1-channel 8-bit image is not --gt-format kitti"},
      {rgb, GtFormat::kAuto, "3-channel 8-bit image is not ground truth"},
      {tempPath("gt/none.png"), GtFormat::kAuto, "none.png: no such file"},
      {grey, GtFormat::kPfm, "not a one-channel PFM"},
  };
  for (const auto& [path, format, message] : cases) {
    try {
      readGroundTruth(path, format, 1.0);
      ADD_FAILURE() << path << " accepted as " << gtFormatName(format);
    } catch (const stereo::ToolError& e) {
      EXPECT_EQ(e.code(), stereo::kExitInput);
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

// Half size: INTER_NEAREST takes one source pixel per output pixel and the values halve;
// an unknown source pixel gives an unknown output pixel and never a blend.
TEST(EvalScale, HalfSizeHalvesValuesUnknownStaysUnknown) {
  cv::Mat gt = (cv::Mat_<float>(2, 4) << 10.f, kNan, kNan, 30.f, 11.f, 21.f, 31.f, 41.f);
  const cv::Mat half = scaleGroundTruth(gt, cv::Size(2, 1), 0.5);
  ASSERT_EQ(half.size(), cv::Size(2, 1));
  // OpenCV's INTER_NEAREST maps output x to floor(x / 0.5) = 0, 2 of the first row.
  EXPECT_EQ(half.at<float>(0, 0), 5.f);
  expectUnknown(half, 0, 1);
  const cv::Mat same = scaleGroundTruth(gt, gt.size(), 1.0);
  EXPECT_EQ(same.at<float>(1, 3), 41.f);
  expectUnknown(same, 0, 1);
}

TEST(EvalScale, SizeCheckNamesBothFiles) {
  const cv::Mat gt(64, 95, CV_32FC1, cv::Scalar(1));
  EXPECT_NO_THROW(checkGroundTruthSize(gt, cv::Size(95, 64), "g.pfm", "l.png"));
  try {
    checkGroundTruthSize(gt, cv::Size(96, 64), "g.pfm", "l.png");
    ADD_FAILURE() << "size mismatch accepted";
  } catch (const stereo::ToolError& e) {
    EXPECT_EQ(e.code(), stereo::kExitInput);
    EXPECT_STREQ(e.what(), "the ground truth differs in size: g.pfm is 95x64, l.png is 96x64");
  }
}

}  // namespace
}  // namespace banet::eval
