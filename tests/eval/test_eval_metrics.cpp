// The metrics on 2x3 maps whose values are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "eval/metrics.h"

namespace banet::eval {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

cv::Mat map2x3(std::initializer_list<float> values) {
  cv::Mat m(2, 3, CV_32FC1);
  auto v = values.begin();
  for (int i = 0; i < 6; ++i) m.at<float>(i / 3, i % 3) = *v++;
  return m;
}

// Integer-valued errors of exactly 1, 2 and 3 px: '>' keeps them out of bad-1/2/3.
TEST(EvalMetrics, ThresholdsAreStrictlyGreater) {
  const cv::Mat gt = map2x3({10, 10, 10, 10, 10, 10});
  const cv::Mat d = map2x3({10, 11, 12, 13, 14, 6});  // errors 0 1 2 3 4 4
  const ErrorCounts c = countErrors(d, gt);
  EXPECT_EQ(c.valid, 6);
  EXPECT_EQ(c.bad1, 4);  // 2 3 4 4
  EXPECT_EQ(c.bad2, 3);  // 3 4 4
  EXPECT_EQ(c.bad3, 2);  // 4 4
  const Metrics m = metricsOf(c);
  // Sums of a few small integers are exact in double: equality holds.
  EXPECT_EQ(m.epe, 14.0 / 6.0);
  EXPECT_EQ(m.bad1, 100.0 * 4 / 6);
  EXPECT_EQ(m.bad3, 100.0 * 2 / 6);
}

// 0, inf, NaN and negative ground truth are unknown: not counted anywhere.
TEST(EvalMetrics, UnknownGroundTruthIsSkipped) {
  const cv::Mat gt = map2x3({0, kInf, kNan, -4, 8, 20});
  const cv::Mat d = map2x3({50, 50, 50, 50, 9.5f, 20});  // errors at the known: 1.5, 0
  const Metrics m = metricsOf(countErrors(d, gt));
  EXPECT_EQ(m.valid, 2);
  EXPECT_EQ(m.epe, 0.75);
  EXPECT_EQ(m.bad1, 50.0);
  EXPECT_EQ(m.bad2, 0.0);
}

// D1 needs both: > 3 px AND > 5 % of gt. gt 100: 5 % = 5 px, so a 4 px error is bad-3 but
// not D1; gt 40: 5 % = 2 px, so 4 px is both; exactly 5 px at gt 100 is not (> 5 %).
TEST(EvalMetrics, D1NeedsBothThresholds) {
  const cv::Mat gt = map2x3({100, 40, 100, 100, 60, 20});
  const cv::Mat d = map2x3({104, 44, 105, 106, 63, 22});  // errors 4 4 5 6 3 2
  const ErrorCounts c = countErrors(d, gt);
  EXPECT_EQ(c.bad3, 4);  // 4 4 5 6
  EXPECT_EQ(c.d1, 2);    // 40:4 (> 2 px), 100:6 (> 5 px)
}

// A non-finite estimate scores as 0 px: error = gt.
TEST(EvalMetrics, NonFiniteEstimateCountsAsZero) {
  const cv::Mat gt = map2x3({10, 10, 10, 10, 10, 10});
  const cv::Mat d = map2x3({kNan, 10, 10, 10, 10, 10});
  const ErrorCounts c = countErrors(d, gt);
  EXPECT_EQ(c.error_sum, 10.0);
  EXPECT_EQ(c.d1, 1);
}

// Pixel-weighted totals add the counts; the mean of pairs averages the pair values and
// skips a pair with no known pixel.
TEST(EvalMetrics, TotalsAndMeanOfPairs) {
  ErrorCounts a{6, 6.0, 3, 0, 0, 0};  // EPE 1, bad-1 50 %
  ErrorCounts b{2, 6.0, 2, 2, 2, 2};  // EPE 3, bad-1 100 %
  ErrorCounts sum = a;
  sum += b;
  const Metrics all = metricsOf(sum);
  EXPECT_EQ(all.valid, 8);
  EXPECT_EQ(all.epe, 12.0 / 8);
  EXPECT_EQ(all.bad1, 100.0 * 5 / 8);
  const Metrics mean = meanOfPairs({metricsOf(a), metricsOf(b), metricsOf(ErrorCounts{})});
  EXPECT_EQ(mean.epe, 2.0);
  EXPECT_EQ(mean.bad1, 75.0);
  EXPECT_EQ(mean.valid, 8);
  EXPECT_TRUE(std::isnan(metricsOf(ErrorCounts{}).epe));
  EXPECT_TRUE(std::isnan(meanOfPairs({}).d1));
}

}  // namespace
}  // namespace banet::eval
