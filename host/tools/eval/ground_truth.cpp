#include "eval/ground_truth.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/exit_codes.h"
#include "stereo/options.h"
#include "stereo/pfm.h"

namespace banet::eval {
namespace {

using stereo::kExitInput;
using stereo::ToolError;

std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

cv::Mat readPng(const std::string& path) {
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ToolError(kExitInput, path + ": cannot decode: " + e.what());
  }
  if (image.empty()) throw ToolError(kExitInput, path + ": not an image OpenCV can read");
  return image;
}

// One-channel integer image / divisor, with 0 (the formats' "no disparity") unknown.
cv::Mat fromInteger(const cv::Mat& image, double divisor) {
  cv::Mat gt;
  image.convertTo(gt, CV_32F, 1.0 / divisor);
  gt.setTo(std::numeric_limits<float>::quiet_NaN(), image == 0);
  return gt;
}

void markUnknown(cv::Mat& gt) {
  for (int y = 0; y < gt.rows; ++y) {
    float* g = gt.ptr<float>(y);
    for (int x = 0; x < gt.cols; ++x)
      if (!(std::isfinite(g[x]) && g[x] > 0.f)) g[x] = std::numeric_limits<float>::quiet_NaN();
  }
}

// "3-channel 8-bit image"
std::string describe(const cv::Mat& image) {
  const int depth = image.depth();
  const char* bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : "non-8/16-bit";
  return std::to_string(image.channels()) + "-channel " + bits + " image";
}

GtFormat formatOfImage(const cv::Mat& image) {
  if (image.channels() == 1 && image.depth() == CV_16U) return GtFormat::kKitti;
  if (image.channels() == 1 && image.depth() == CV_8U) return GtFormat::kPng8;
  return GtFormat::kAuto;
}

}  // namespace

GroundTruth readGroundTruth(const std::string& path, GtFormat format, double png8_scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ToolError(kExitInput, path + ": no such file (ground truth)");
  GroundTruth result;
  if (format == GtFormat::kPfm ||
      (format == GtFormat::kAuto &&
       stereo::disparityFormatOf(path) == stereo::DisparityFormat::kPfm)) {
    result.disparity = stereo::readPfm(path);
    result.format = GtFormat::kPfm;
  } else {
    const cv::Mat image = readPng(path);
    const GtFormat found = formatOfImage(image);
    if (found == GtFormat::kAuto || (format != GtFormat::kAuto && format != found))
      throw ToolError(kExitInput, path + ": a " + describe(image) + " is not " +
                                      (format == GtFormat::kAuto
                                           ? std::string("ground truth")
                                           : std::string("--gt-format ") + gtFormatName(format)) +
                                      " (pfm: .pfm file, kitti: 16-bit grey PNG, png8: 8-bit "
                                      "grey PNG)");
    result.format = found;
    result.disparity = fromInteger(image, found == GtFormat::kKitti ? 256.0 : png8_scale);
  }
  markUnknown(result.disparity);
  return result;
}

cv::Mat scaleGroundTruth(const cv::Mat& gt, cv::Size size, double scale) {
  CV_Assert(gt.type() == CV_32FC1);
  if (size == gt.size() && scale == 1.0) return gt.clone();
  cv::Mat scaled;
  cv::resize(gt, scaled, size, 0, 0, cv::INTER_NEAREST);
  scaled *= scale;  // NaN * scale stays NaN
  return scaled;
}

void checkGroundTruthSize(const cv::Mat& gt, cv::Size left, const std::string& gt_path,
                          const std::string& left_path) {
  if (gt.size() != left)
    throw ToolError(kExitInput, "the ground truth differs in size: " + gt_path + " is " +
                                    sizeText(gt.size()) + ", " + left_path + " is " +
                                    sizeText(left));
}

}  // namespace banet::eval
