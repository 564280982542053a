// Reading the stereo pair and writing the 8/16-bit pictures, through OpenCV.
// Every failure throws ToolError(kExitInput) with a message that names the file.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "banet/banet.h"

namespace banet::stereo {

struct StereoPair {
  cv::Mat left, right;  // BGR8, the network's input size
  cv::Size original;    // size as read, before --scale
};

// Reads any image OpenCV reads as BGR8 (grey is replicated, 16-bit is scaled down). A
// header that claims more than BANET_MAX_IMAGE_SIDE a side once resized by `scale` is
// refused before the picture is decoded (stereo/image_header.h).
cv::Mat readImage(const std::string& path, double scale = 1.0);

// Both images of one size, resized by `scale` (INTER_AREA) and at least 32x32.
StereoPair loadPair(const std::string& left, const std::string& right, double scale);

// A view of a BGR8 matrix for banet_compute (no copy: `bgr` must outlive it).
banet_image toBanetImage(const cv::Mat& bgr);

// Writes `image` (any type imwrite takes for the file's extension), creating parent folders.
void writeImage(const std::string& path, const cv::Mat& image);

// KITTI disparity PNG: 16-bit, value = round(d * 256), 0 where d <= 0 or not finite,
// saturated at 65535 (d >= 256 px).
cv::Mat kittiDisparity(const cv::Mat& disparity);

// 8-bit grey of a [0, 1] plane: round(v * 255), clamped.
cv::Mat unitToGray8(const cv::Mat& plane);

// Creates the folders above `path` (nothing for a bare file name).
void createParentFolders(const std::string& path);

}  // namespace banet::stereo
