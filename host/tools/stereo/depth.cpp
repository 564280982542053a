#include "stereo/depth.h"

#include <cmath>
#include <limits>

namespace banet::stereo {

cv::Mat depthFromDisparity(const cv::Mat& disparity, double focal_px, double baseline) {
  CV_Assert(disparity.type() == CV_32FC1);
  cv::Mat depth(disparity.size(), CV_32FC1);
  const double fb = focal_px * baseline;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    float* z = depth.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x)
      z[x] = d[x] > 0.f && std::isfinite(d[x]) ? static_cast<float>(fb / d[x])
                                               : std::numeric_limits<float>::infinity();
  }
  return depth;
}

}  // namespace banet::stereo
