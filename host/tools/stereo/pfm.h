// Portable float map (PFM), one channel: "Pf\n<width> <height>\n<scale>\n" then float rows
// from the bottom row up; a negative scale means little-endian values. OpenCV's codec reads
// the rows; the header is checked here first, and writing stays here (pfm.cpp says why).
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace banet::stereo {

// Writes a CV_32FC1 plane (non-finite values are kept); throws ToolError(kExitInput).
void writePfm(const std::string& path, const cv::Mat& plane);

// Reads a one-channel PFM of either byte order into a top-down CV_32FC1 plane, the values
// divided by |scale| as OpenCV does (disparity files have scale -1 or 1); throws
// ToolError(kExitInput) for a missing, truncated or malformed file.
cv::Mat readPfm(const std::string& path);

}  // namespace banet::stereo
