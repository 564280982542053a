// PFM writer and reader of banet_stereo (host/tools/stereo/pfm.h) against OpenCV's PFM decoder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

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

// readPfm leaves the rows to OpenCV (either byte order, divided by |scale|): disparity files
// have scale -1 or 1, so their values are read as stored.
TEST(CliPfm, ReaderDividesByTheScaleAsOpenCvDoes) {
  const std::string path = tempPath("scale2.pfm");
  std::ofstream out(path, std::ios::binary);
  const float value = 8.f;
  out << "Pf\n1 1\n-2.0\n";
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
  out.close();
  EXPECT_EQ(readPfm(path).at<float>(0, 0), 4.f);
}

// Each bad file gets the reader's own message, and OpenCV prints nothing: the header is
// checked before OpenCV reads the rows.
TEST(CliPfm, ReaderRejectsBadFiles) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"truncated", "Pf\n4 4\n-1.0\n0123"},  {"colour", "PF\n1 1\n-1.0\n012345678901"},
      {"crlf", "Pf\r\n1 1\r\n-1.0\r\n0123"}, {"two_spaces", "Pf\n1  1\n-1.0\n0123"},
      {"zero_scale", "Pf\n1 1\n0\n0123"},    {"nan_scale", "Pf\n1 1\nnan\n0123"},
      {"huge", "Pf\n99999 1\n-1.0\n0123"},   {"negative", "Pf\n-1 1\n-1.0\n0123"},
      {"header_only", "Pf\n1 1\n-1.0"},      {"empty", ""},
  };
  std::vector<std::pair<std::string, std::string>> cases = {
      {tempPath("absent.pfm"), "cannot open"}};
  for (const auto& [name, bytes] : files) {
    const std::string path = tempPath("bad_" + name + ".pfm");
    std::ofstream(path, std::ios::binary) << bytes;
    cases.emplace_back(path, name == "truncated" ? "truncated PFM data" : "not a one-channel PFM");
  }
  for (const auto& [path, message] : cases) {
    ::testing::internal::CaptureStderr();
    try {
      readPfm(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const ToolError& e) {
      EXPECT_EQ(e.code(), kExitInput);
      EXPECT_NE(std::string(e.what()).find(path + ": " + message), std::string::npos) << e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << path;
  }
}

}  // namespace
}  // namespace banet::stereo
