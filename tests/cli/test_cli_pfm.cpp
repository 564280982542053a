// PFM writer and reader of banet_stereo against OpenCV's PFM decoder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cli_test_paths.h"
#include "stereo/exit_codes.h"
#include "stereo/pfm.h"

namespace banet::stereo {
namespace {

// Distinct values per pixel (so a flipped or shifted row shows), odd size.
cv::Mat pattern(int w, int h) {
  cv::Mat m(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<float>(y, x) = 1000.f * y + x + 0.25f;
  return m;
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(CliPfm, HeaderAndBottomUpRows) {
  const std::string path = tempPath("rows.pfm");
  writePfm(path, pattern(3, 2));
  const std::string bytes = fileBytes(path);
  const std::string header = "Pf\n3 2\n-1.0\n";  // -1: little-endian (this host)
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  ASSERT_EQ(bytes.size(), header.size() + 6 * sizeof(float));
  float first = 0;
  std::memcpy(&first, bytes.data() + header.size(), sizeof first);
  EXPECT_EQ(first, 1000.25f) << "the first stored row is the bottom row (y = 1)";
}

TEST(CliPfm, OpenCvReadsWhatWeWrite) {
  const std::string path = tempPath("opencv.pfm");
  cv::Mat m = pattern(37, 19);
  m.at<float>(3, 4) = std::numeric_limits<float>::infinity();
  m.at<float>(5, 6) = -2.5f;
  writePfm(path, m);
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(cv::norm(back != m, cv::NORM_L1), 0) << "every value bit-exact, top row first";
}

TEST(CliPfm, ReaderRoundTripsAndSwapsBigEndian) {
  const std::string path = tempPath("round.pfm");
  const cv::Mat m = pattern(5, 4);
  writePfm(path, m);
  EXPECT_EQ(cv::norm(readPfm(path) != m, cv::NORM_L1), 0);

  // The same plane written big-endian by hand (positive scale).
  const std::string big = tempPath("big.pfm");
  std::ofstream out(big, std::ios::binary);
  out << "Pf\n5 4\n1.0\n";
  for (int y = m.rows - 1; y >= 0; --y)
    for (int x = 0; x < m.cols; ++x) {
      unsigned char b[4];
      std::memcpy(b, &m.at<float>(y, x), 4);
      const char swapped[4] = {static_cast<char>(b[3]), static_cast<char>(b[2]),
                               static_cast<char>(b[1]), static_cast<char>(b[0])};
      out.write(swapped, 4);
    }
  out.close();
  EXPECT_EQ(cv::norm(readPfm(big) != m, cv::NORM_L1), 0);
}

TEST(CliPfm, ReaderRejectsBadFiles) {
  const std::string truncated = tempPath("truncated.pfm");
  std::ofstream(truncated, std::ios::binary) << "Pf\n4 4\n-1.0\n0123";
  const std::string colour = tempPath("colour.pfm");
  std::ofstream(colour, std::ios::binary) << "PF\n1 1\n-1.0\n012345678901";
  for (const std::string& path : {truncated, colour, tempPath("absent.pfm")}) {
    try {
      readPfm(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const ToolError& e) {
      EXPECT_EQ(e.code(), kExitInput);
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace banet::stereo
