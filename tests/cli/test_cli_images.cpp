// Picture conversions and pair loading of banet_stereo: KITTI PNG, 8-bit planes, depth,
// size checks and --scale.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cli_test_paths.h"
#include "stereo/depth.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"

namespace banet::stereo {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

cv::Mat row(std::initializer_list<float> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32FC1);
  int i = 0;
  for (float v : values) m.at<float>(0, i++) = v;
  return m;
}

TEST(CliKittiPng, RoundsTimes256ZeroInvalidSaturates) {
  const cv::Mat png = kittiDisparity(row({0.f, -1.f, NAN, 1.f, 10.5f, 1.f / 512 + 1e-4f, 300.f}));
  ASSERT_EQ(png.type(), CV_16UC1);
  const std::uint16_t want[] = {0, 0, 0, 256, 2688, 1, 65535};
  for (int i = 0; i < png.cols; ++i) EXPECT_EQ(png.at<std::uint16_t>(0, i), want[i]) << i;
}

TEST(CliGray8, ScalesUnitIntervalAndClamps) {
  const cv::Mat g = unitToGray8(row({0.f, 0.5f, 1.f, -0.2f, 1.7f}));
  ASSERT_EQ(g.type(), CV_8UC1);
  const int want[] = {0, 128, 255, 0, 255};
  for (int i = 0; i < g.cols; ++i) EXPECT_EQ(g.at<std::uint8_t>(0, i), want[i]) << i;
}

TEST(CliDepth, FocalTimesBaselineOverDisparity) {
  const cv::Mat z = depthFromDisparity(row({2.f, 50.f, 0.f, -3.f, NAN, kInf}), 100.0, 0.5);
  EXPECT_FLOAT_EQ(z.at<float>(0, 0), 25.f);
  EXPECT_FLOAT_EQ(z.at<float>(0, 1), 1.f);
  for (int i = 2; i < 6; ++i) EXPECT_EQ(z.at<float>(0, i), kInf) << "no finite depth at " << i;
}

TEST(CliPair, ScaleUsesAreaAndKeepsTheOriginalSize) {
  const std::string l = tempPath("pair_l.png"), r = tempPath("pair_r.png");
  cv::Mat img(70, 101, CV_8UC3, cv::Scalar(10, 20, 30));
  img(cv::Rect(0, 0, 2, 2)).setTo(cv::Scalar(250, 250, 250));
  ASSERT_TRUE(cv::imwrite(l, img));
  ASSERT_TRUE(cv::imwrite(r, img));
  const StereoPair pair = loadPair(l, r, 0.5);
  EXPECT_EQ(pair.original, cv::Size(101, 70));
  EXPECT_EQ(pair.left.size(), cv::Size(51, 35));  // rounded to the nearest pixel
  EXPECT_EQ(pair.left.type(), CV_8UC3);
  // INTER_AREA averages: the 2x2 white block is one bright pixel, not aliased away.
  EXPECT_GT(pair.left.at<cv::Vec3b>(0, 0)[0], 200);
  const banet_image view = toBanetImage(pair.left);
  EXPECT_EQ(view.width, 51);
  EXPECT_EQ(view.height, 35);
  EXPECT_EQ(view.format, BANET_PIXEL_BGR8);
  EXPECT_GE(view.stride, 51 * 3);
}

TEST(CliPair, GrayIsReplicatedAndTooSmallAfterScaleFails) {
  const std::string g = tempPath("gray.png");
  ASSERT_TRUE(cv::imwrite(g, cv::Mat(40, 40, CV_8UC1, cv::Scalar(77))));
  const StereoPair pair = loadPair(g, g, 1.0);
  EXPECT_EQ(pair.left.type(), CV_8UC3);
  EXPECT_EQ(pair.left.at<cv::Vec3b>(5, 5), cv::Vec3b(77, 77, 77));
  try {
    loadPair(g, g, 0.5);
    ADD_FAILURE() << "20x20 accepted";
  } catch (const ToolError& e) {
    EXPECT_EQ(e.code(), kExitInput);
    EXPECT_NE(std::string(e.what()).find("20x20 after --scale"), std::string::npos) << e.what();
  }
}

// A one-channel PFM as input: OpenCV's reader keeps its one channel whatever it is asked
// for, so readImage replicates it as for grey PNGs.
TEST(CliPair, GreyPfmBecomesBgr) {
  const std::string f = tempPath("grey.pfm");
  ASSERT_TRUE(cv::imwrite(f, cv::Mat(40, 40, CV_32FC1, cv::Scalar(0.5))));
  const cv::Mat image = readImage(f);
  EXPECT_EQ(image.type(), CV_8UC3);
  EXPECT_EQ(image.size(), cv::Size(40, 40));
}

// An image the user may not read is a permission problem, not "not an image".
TEST(CliPair, UnreadableImageNamesThePermission) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads any file, so no permission error can occur";
  const std::string g = tempPath("secret.png");
  ASSERT_TRUE(cv::imwrite(g, cv::Mat(40, 40, CV_8UC1, cv::Scalar(77))));
  std::filesystem::permissions(g, std::filesystem::perms::none);
  try {
    readImage(g);
    ADD_FAILURE() << "an unreadable file was read";
  } catch (const ToolError& e) {
    EXPECT_EQ(e.code(), kExitInput);
    EXPECT_NE(std::string(e.what()).find("cannot open: Permission denied"), std::string::npos)
        << e.what();
  }
  std::filesystem::permissions(g, std::filesystem::perms::owner_all);
}

}  // namespace
}  // namespace banet::stereo
