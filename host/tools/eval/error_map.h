// The --error-map pictures (docs/eval.md, "Error maps").
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace banet::eval {

// BGR8 of |d - gt| in the KITTI devkit's log colour map: the error in units of the D1
// threshold, n = min(err / 3 px, err / (5 % of gt)), in ten bands from dark blue
// (n < 1/16) through pale (n < 1: within 3 px or 5 %, not a D1 outlier) to dark red
// (n >= 16). Black where the ground truth is unknown. A non-finite estimate counts as 0 px.
cv::Mat errorColors(const cv::Mat& disparity, const cv::Mat& gt);

// A file-name stem per pair, from the left image's name without extension; where stems
// repeat (Middlebury's <scene>/im0.png) the parent folder's name goes before it
// ("Adirondack_im0"), and where that repeats too, the pair's 1-based number ("3_im0").
std::vector<std::string> uniqueStems(const std::vector<std::string>& left_paths);

// Writes DIR/<stem>_error.png and DIR/<stem>_disp.png (the disparity in the shared turbo
// colour map with a legend, over the ground truth's range so pictures compare), and with
// `sgbm` non-empty DIR/<stem>_sgbm_error.png and DIR/<stem>_sgbm_disp.png. Creates DIR.
void writeErrorMaps(const std::string& dir, const std::string& stem, const cv::Mat& gt,
                    const cv::Mat& banet, const cv::Mat& sgbm);

}  // namespace banet::eval
