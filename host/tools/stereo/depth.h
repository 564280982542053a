// Depth from disparity for a rectified pair: depth = focal * baseline / disparity.
#pragma once

#include <opencv2/core.hpp>

namespace banet::stereo {

// focal in pixels of `disparity`'s resolution; the depth is in the baseline's unit.
// A disparity <= 0 (or not finite) has no finite depth: +inf.
cv::Mat depthFromDisparity(const cv::Mat& disparity, double focal_px, double baseline);

}  // namespace banet::stereo
