#include "eval/metrics.h"

#include <cmath>
#include <limits>

namespace banet::eval {

ErrorCounts& ErrorCounts::operator+=(const ErrorCounts& other) {
  valid += other.valid;
  error_sum += other.error_sum;
  bad1 += other.bad1;
  bad2 += other.bad2;
  bad3 += other.bad3;
  d1 += other.d1;
  return *this;
}

bool knownGroundTruth(float gt) {
  return std::isfinite(gt) && gt > 0.f;
}

ErrorCounts countErrors(const cv::Mat& disparity, const cv::Mat& gt) {
  CV_Assert(disparity.type() == CV_32FC1 && gt.type() == CV_32FC1 && disparity.size() == gt.size());
  ErrorCounts c;
  for (int y = 0; y < gt.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = gt.ptr<float>(y);
    for (int x = 0; x < gt.cols; ++x) {
      if (!knownGroundTruth(g[x])) continue;
      const double estimate = std::isfinite(d[x]) ? d[x] : 0.0;
      const double e = std::abs(estimate - g[x]);
      ++c.valid;
      c.error_sum += e;
      c.bad1 += e > 1.0;
      c.bad2 += e > 2.0;
      c.bad3 += e > 3.0;
      c.d1 += e > 3.0 && e > 0.05 * g[x];
    }
  }
  return c;
}

Metrics metricsOf(const ErrorCounts& c) {
  Metrics m;
  m.valid = c.valid;
  if (c.valid == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.epe = m.bad1 = m.bad2 = m.bad3 = m.d1 = nan;
    return m;
  }
  const double n = static_cast<double>(c.valid);
  m.epe = c.error_sum / n;
  m.bad1 = 100.0 * c.bad1 / n;
  m.bad2 = 100.0 * c.bad2 / n;
  m.bad3 = 100.0 * c.bad3 / n;
  m.d1 = 100.0 * c.d1 / n;
  return m;
}

Metrics meanOfPairs(const std::vector<Metrics>& pairs) {
  Metrics mean;
  int counted = 0;
  for (const Metrics& p : pairs) {
    if (p.valid == 0) continue;
    ++counted;
    mean.valid += p.valid;
    mean.epe += p.epe;
    mean.bad1 += p.bad1;
    mean.bad2 += p.bad2;
    mean.bad3 += p.bad3;
    mean.d1 += p.d1;
  }
  if (counted == 0) return metricsOf(ErrorCounts{});
  for (double* v : {&mean.epe, &mean.bad1, &mean.bad2, &mean.bad3, &mean.d1}) *v /= counted;
  return mean;
}

}  // namespace banet::eval
