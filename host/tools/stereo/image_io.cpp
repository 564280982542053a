#include "stereo/image_io.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/atomic_file.h"
#include "stereo/exit_codes.h"
#include "stereo/image_header.h"

namespace banet::stereo {
namespace {

std::string sizeText(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

cv::Mat readImage(const std::string& path, double scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ToolError(kExitInput, path + ": no such file");
  // imread says only "empty" for a file it may not open: name the reason first.
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw ToolError(kExitInput, path + ": cannot open: " + std::strerror(errno));
  }
  // OpenCV allocates what a header claims before it decodes a row (up to 2^30 pixels):
  // refuse a picture the network could not take even after --scale first.
  if (const auto claimed = claimedImageSize(path)) {
    const auto scaled = [scale](std::uint64_t side) {
      return static_cast<double>(side) * scale > BANET_MAX_IMAGE_SIDE + 0.5;
    };
    if (scaled(claimed->width) || scaled(claimed->height))
      throw ToolError(kExitInput, path + ": its header claims " + std::to_string(claimed->width) +
                                      "x" + std::to_string(claimed->height) + ", more than " +
                                      std::to_string(BANET_MAX_IMAGE_SIDE) + " a side" +
                                      (scale != 1.0 ? " after --scale" : "") +
                                      " (the network's limit); not decoded");
  }
  cv::Mat image;
  try {
    // Pixels as stored: a stereo pair is rectified as stored, so no EXIF rotation.
    image = cv::imread(path, cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION);
  } catch (const cv::Exception& e) {
    throw ToolError(kExitInput, path + ": cannot decode: " + e.what());
  }
  if (image.empty())
    throw ToolError(kExitInput, path + ": not an image OpenCV can read (PNG, JPEG, PPM, ...)");
  // IMREAD_COLOR gives 8-bit BGR for every format but a one-channel PFM, which OpenCV 4.6
  // returns as one 8-bit channel (found by tests/fuzz/fuzz_image.cpp).
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  if (image.type() != CV_8UC3)
    throw ToolError(kExitInput, path + ": decoded as " + cv::typeToString(image.type()) +
                                    ", not as an 8-bit colour picture");
  return image;
}

StereoPair loadPair(const std::string& left, const std::string& right, double scale) {
  StereoPair pair;
  pair.left = readImage(left, scale);
  pair.right = readImage(right, scale);
  pair.original = pair.left.size();
  if (pair.left.size() != pair.right.size())
    throw ToolError(kExitInput, "the pair differs in size: " + left + " is " +
                                    sizeText(pair.left.size()) + ", " + right + " is " +
                                    sizeText(pair.right.size()) +
                                    " (rectified pairs have one size)");
  if (scale != 1.0) {
    const cv::Size scaled(static_cast<int>(std::lround(pair.original.width * scale)),
                          static_cast<int>(std::lround(pair.original.height * scale)));
    if (scaled.width < 1 || scaled.height < 1)
      throw ToolError(kExitInput, "--scale " + std::to_string(scale) + " makes " +
                                      sizeText(pair.original) + " empty");
    // INTER_AREA averages the pixels a shrunk pixel covers (no aliasing); it is bilinear
    // when enlarging.
    cv::resize(pair.left, pair.left, scaled, 0, 0, cv::INTER_AREA);
    cv::resize(pair.right, pair.right, scaled, 0, 0, cv::INTER_AREA);
  }
  if (pair.left.cols < 32 || pair.left.rows < 32)
    throw ToolError(kExitInput, left + ": " + sizeText(pair.left.size()) +
                                    (scale != 1.0 ? " after --scale" : "") +
                                    " is smaller than the 32x32 the network needs");
  return pair;
}

banet_image toBanetImage(const cv::Mat& bgr) {
  banet_image image;
  image.width = bgr.cols;
  image.height = bgr.rows;
  image.stride = static_cast<ptrdiff_t>(bgr.step);
  image.format = BANET_PIXEL_BGR8;
  image.data = bgr.data;
  return image;
}

void createParentFolders(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec)
    throw ToolError(kExitInput,
                    path + ": cannot create folder " + parent.string() + ": " + ec.message());
}

void writeImage(const std::string& path, const cv::Mat& image) {
  createParentFolders(path);
  writeAtomically(path, [&](const std::string& file) {
    bool written = false;
    try {
      written = cv::imwrite(file, image);
    } catch (const cv::Exception& e) {
      throw ToolError(kExitInput, path + ": cannot write: " + e.what());
    }
    if (!written)
      throw ToolError(kExitInput,
                      path + ": cannot write (unknown extension, unwritable place or disk full)");
  });
}

cv::Mat kittiDisparity(const cv::Mat& disparity) {
  CV_Assert(disparity.type() == CV_32FC1);
  cv::Mat png(disparity.size(), CV_16UC1);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    auto* out = png.ptr<std::uint16_t>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      const float v = d[x];
      // KITTI reserves 0 for "no disparity"; !(v > 0) also catches NaN.
      out[x] = !(v > 0.f)             ? 0
               : v >= 65535.f / 256.f ? 65535
                                      : static_cast<std::uint16_t>(std::lround(v * 256.f));
    }
  }
  return png;
}

cv::Mat unitToGray8(const cv::Mat& plane) {
  CV_Assert(plane.type() == CV_32FC1);
  cv::Mat gray;
  plane.convertTo(gray, CV_8UC1, 255.0);  // rounds and saturates
  return gray;
}

}  // namespace banet::stereo
