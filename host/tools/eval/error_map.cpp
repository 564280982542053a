#include "eval/error_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "eval/metrics.h"
#include "stereo/colormap.h"
#include "stereo/image_io.h"

namespace banet::eval {
namespace {

namespace fs = std::filesystem;

// KITTI devkit (devkit/cpp/utils.h, LC): [lo, hi) of the normalised error and its RGB.
struct Band {
  float lo, hi;
  unsigned char r, g, b;
};
constexpr Band kBands[] = {
    {0.f, 0.0625f, 49, 54, 149},  {0.0625f, 0.125f, 69, 117, 180}, {0.125f, 0.25f, 116, 173, 209},
    {0.25f, 0.5f, 171, 217, 233}, {0.5f, 1.f, 224, 243, 248},      {1.f, 2.f, 254, 224, 144},
    {2.f, 4.f, 253, 174, 97},     {4.f, 8.f, 244, 109, 67},        {8.f, 16.f, 215, 48, 39},
    {16.f, INFINITY, 165, 0, 38},
};

cv::Vec3b bandColor(float normalised_error) {
  for (const Band& band : kBands)
    if (normalised_error < band.hi) return {band.b, band.g, band.r};
  const Band& top = kBands[std::size(kBands) - 1];
  return {top.b, top.g, top.r};
}

cv::Mat colourDisparity(const cv::Mat& disparity, stereo::ColorRange range) {
  return stereo::withLegend(stereo::colorize(disparity, range), range, "disparity, px");
}

}  // namespace

cv::Mat errorColors(const cv::Mat& disparity, const cv::Mat& gt) {
  CV_Assert(disparity.type() == CV_32FC1 && gt.type() == CV_32FC1 && disparity.size() == gt.size());
  cv::Mat colors(gt.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < gt.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = gt.ptr<float>(y);
    auto* c = colors.ptr<cv::Vec3b>(y);
    for (int x = 0; x < gt.cols; ++x) {
      if (!knownGroundTruth(g[x])) continue;
      const float error = std::abs((std::isfinite(d[x]) ? d[x] : 0.f) - g[x]);
      c[x] = bandColor(std::min(error / 3.f, error / (0.05f * g[x])));
    }
  }
  return colors;
}

std::vector<std::string> uniqueStems(const std::vector<std::string>& left_paths) {
  auto countOf = [](const std::vector<std::string>& names) {
    std::map<std::string, int> count;
    for (const std::string& n : names) ++count[n];
    return count;
  };
  std::vector<std::string> stems;
  for (const std::string& p : left_paths) stems.push_back(fs::path(p).stem().string());
  const auto stem_count = countOf(stems);
  for (size_t i = 0; i < stems.size(); ++i)
    if (stem_count.at(stems[i]) > 1) {
      const std::string folder = fs::path(left_paths[i]).parent_path().filename().string();
      if (!folder.empty()) stems[i] = folder + "_" + stems[i];
    }
  const auto qualified_count = countOf(stems);
  for (size_t i = 0; i < stems.size(); ++i)
    if (qualified_count.at(stems[i]) > 1)
      stems[i] = std::to_string(i + 1) + "_" + fs::path(left_paths[i]).stem().string();
  return stems;
}

void writeErrorMaps(const std::string& dir, const std::string& stem, const cv::Mat& gt,
                    const cv::Mat& banet, const cv::Mat& sgbm) {
  // One range for every disparity picture of the pair: the ground truth's, unless it has
  // no known pixel.
  const bool gt_known = cv::countNonZero(gt > 0) > 0;  // NaN compares false
  const stereo::ColorRange range = stereo::autoRange(gt_known ? gt : banet);
  const fs::path base = fs::path(dir) / stem;
  stereo::writeImage(base.string() + "_error.png", errorColors(banet, gt));
  stereo::writeImage(base.string() + "_disp.png", colourDisparity(banet, range));
  if (sgbm.empty()) return;
  stereo::writeImage(base.string() + "_sgbm_error.png", errorColors(sgbm, gt));
  stereo::writeImage(base.string() + "_sgbm_disp.png", colourDisparity(sgbm, range));
}

}  // namespace banet::eval
