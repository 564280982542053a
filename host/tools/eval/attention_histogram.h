// banet_eval --attention: how the network's attention map A splits the cost volume between
// its two aggregation branches. A near 1 sends a pixel through the detail branch, near 0
// through the smooth one; a trained bilateral split uses both (issue 16 watches for it).
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace banet::eval {

class AttentionHistogram {
 public:
  static constexpr int kBins = 10;  // [0, 0.1), [0.1, 0.2), ..., [0.9, 1]

  // Adds every pixel of a CV_32FC1 map in [0, 1]: values outside are clamped into the end
  // bins, NaNs counted apart (a broken output must show, not vanish from the shares).
  void add(const cv::Mat& attention);
  AttentionHistogram& operator+=(const AttentionHistogram& other);

  long long pixels() const { return pixels_; }  // NaNs included
  long long nans() const { return nans_; }
  double mean() const;  // of the numbers
  // % of the pixels in bin b.
  double share(int bin) const;
  double shareBelow(double a) const;  // a: a bin edge (0.1, 0.2, ...)
  double shareAbove(double a) const;

 private:
  std::array<long long, kBins> counts_{};
  double sum_ = 0;
  long long pixels_ = 0;
  long long nans_ = 0;
};

// "mean 0.012; < 0.1: 99.8 %, > 0.9: 0.0 %; bins 99.8 0.2 0.0 ...": one line of the table.
std::string describe(const AttentionHistogram& h);

}  // namespace banet::eval
