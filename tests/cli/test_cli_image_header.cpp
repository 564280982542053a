// claimedImageSize (host/tools/stereo/image_header.h) against OpenCV's own decoding of the
// pictures OpenCV writes, and readImage refusing a header that claims more than the
// network takes before anything is decoded (fuzz finding 3, docs/reliability.md).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cli_test_paths.h"
#include "stereo/exit_codes.h"
#include "stereo/image_header.h"
#include "stereo/image_io.h"

namespace banet::stereo {
namespace {

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// Every format OpenCV writes here whose header the parser knows: the claimed size is the
// size OpenCV decodes. 45x33 has no side that reads the same in either byte order.
TEST(CliImageHeader, ClaimsWhatOpenCvDecodes) {
  cv::Mat picture(33, 45, CV_8UC3);
  cv::randu(picture, 0, 255);
  cv::Mat grey(33, 45, CV_8UC1, cv::Scalar(9)), plane(33, 45, CV_32FC1, cv::Scalar(0.25));
  cv::Mat colour_plane;  // PFM holds floats
  picture.convertTo(colour_plane, CV_32F, 1.0 / 255);
  struct Case {
    const char* name;
    const cv::Mat* image;
    std::vector<int> params;
  };
  const Case cases[] = {
      {"a.png", &picture, {}},
      {"a.jpg", &picture, {}},
      {"progressive.jpg", &picture, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
      {"a.bmp", &picture, {}},
      {"a.tif", &picture, {}},
      {"a.webp", &picture, {}},
      {"lossless.webp", &picture, {cv::IMWRITE_WEBP_QUALITY, 101}},
      {"a.ras", &picture, {}},
      {"a.ppm", &picture, {}},
      {"a.pgm", &grey, {}},
      {"ascii.pgm", &grey, {cv::IMWRITE_PXM_BINARY, 0}},
      {"colour.pfm", &colour_plane, {}},
      {"grey.pfm", &plane, {}},
  };
  for (const Case& c : cases) {
    const std::string path = tempPath(std::string("header_") + c.name);
    ASSERT_TRUE(cv::imwrite(path, *c.image, c.params)) << c.name;
    const cv::Mat decoded = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(decoded.empty()) << c.name;
    const auto claimed = claimedImageSize(path);
    ASSERT_TRUE(claimed.has_value()) << c.name << ": header not understood";
    EXPECT_EQ(claimed->width, static_cast<std::uint64_t>(decoded.cols)) << c.name;
    EXPECT_EQ(claimed->height, static_cast<std::uint64_t>(decoded.rows)) << c.name;
  }
}

TEST(CliImageHeader, UnknownOrTruncatedHeadersClaimNothing) {
  const std::string path = tempPath("header_unknown.bin");
  for (const std::string& bytes : {std::string(), std::string("GIF89a\x10\x00"),
                                   std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0", 18),
                                   std::string("\xff\xd8\xff\xe0\x00\x10JFIF", 10),
                                   std::string("P6\n# only a comment"), std::string("II*\0")}) {
    writeBytes(path, {bytes.begin(), bytes.end()});
    EXPECT_FALSE(claimedImageSize(path).has_value()) << bytes.size() << " bytes";
  }
  EXPECT_FALSE(claimedImageSize(tempPath("header_missing.png")).has_value());
}

// Finding 3: a truncated JPEG whose frame header claims 23848x32776. OpenCV allocates the
// claimed picture and returns it, 2.3 GB of grey, after a warning; it is now refused from
// its header, before OpenCV allocates anything.
TEST(CliImageHeader, HugeClaimIsRefusedBeforeDecoding) {
  cv::Mat small(40, 40, CV_8UC3, cv::Scalar(10, 20, 30));
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", small, jpeg));
  std::size_t at = 2, sof = 0;  // walk the segments up to the scan
  while (jpeg[at + 1] != 0xda) {
    if (jpeg[at + 1] == 0xc0) sof = at;
    at += 2 + (jpeg[at + 2] << 8 | jpeg[at + 3]);
  }
  ASSERT_NE(sof, 0u);
  const unsigned char claim[] = {0x80, 0x08, 0x5d, 0x28};  // height 32776, width 23848
  std::memcpy(&jpeg[sof + 5], claim, sizeof claim);
  jpeg.resize(at + 2 + (jpeg[at + 2] << 8 | jpeg[at + 3]) + 16);  // a few bytes of the scan
  const std::string path = tempPath("finding3.jpg");
  writeBytes(path, jpeg);

  try {
    readImage(path);
    ADD_FAILURE() << "a header claiming 23848x32776 was decoded";
  } catch (const ToolError& e) {
    EXPECT_EQ(e.code(), kExitInput);
    EXPECT_NE(std::string(e.what()).find("its header claims 23848x32776, more than 32768 a side"),
              std::string::npos)
        << e.what();
  }
}

// The limit is the network's after --scale: a picture wider than 32768 that --scale 0.5
// brings within it is read.
TEST(CliImageHeader, LimitAppliesAfterScale) {
  const std::string path = tempPath("header_wide.png");
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(2, 40000, CV_8UC3, cv::Scalar(1, 2, 3))));
  try {
    readImage(path);
    ADD_FAILURE() << "40000 wide accepted at scale 1";
  } catch (const ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("claims 40000x2"), std::string::npos) << e.what();
  }
  try {
    readImage(path, 2.0);
    ADD_FAILURE() << "40000 wide accepted at scale 2";
  } catch (const ToolError& e) {
    EXPECT_NE(std::string(e.what()).find("after --scale"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readImage(path, 0.5).size(), cv::Size(40000, 2));
}

}  // namespace
}  // namespace banet::stereo
