#include "tests/reference/ref_disparity_regression.h"

#include <algorithm>
#include <cmath>

namespace banet::ref {

DisparityRegressionResult disparityRegression(const std::vector<float>& agg0,
                                              const std::vector<float>& agg1,
                                              const std::vector<float>& attention, const Shape& s) {
  const std::size_t hw = static_cast<std::size_t>(s.h) * s.w;
  DisparityRegressionResult r{std::vector<float>(hw), std::vector<float>(hw)};
  std::vector<double> cost(s.c);
  for (std::size_t p = 0; p < hw; ++p) {
    const double a = attention[p];
    for (int d = 0; d < s.c; ++d) cost[d] = a * agg0[d * hw + p] + (1.0 - a) * agg1[d * hw + p];
    const double cmax = *std::max_element(cost.begin(), cost.end());
    double sum = 0.0, moment = 0.0;
    for (int d = 0; d < s.c; ++d) {
      const double e = std::exp(cost[d] - cmax);
      sum += e;
      moment += d * e;
    }
    const double d0 = moment / sum;
    double mass = 0.0;
    for (int d = 0; d < s.c; ++d)
      if (std::fabs(d - d0) <= 1.0) mass += std::exp(cost[d] - cmax);
    r.disparity[p] = static_cast<float>(d0);
    r.confidence[p] = static_cast<float>(mass / sum);
  }
  return r;
}

}  // namespace banet::ref
