// banet_eval --attention: the histogram of the attention map
// (host/tools/eval/attention_histogram.*) and its lines in the table.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "eval/attention_histogram.h"
#include "eval/report_table.h"

namespace banet::eval {
namespace {

cv::Mat mapOf(std::initializer_list<float> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32FC1);
  int x = 0;
  for (float v : values) m.at<float>(0, x++) = v;
  return m;
}

TEST(EvalAttention, BinsSharesAndMean) {
  AttentionHistogram h;
  // 0.05 -> bin 0, 0.1 -> bin 1 (the lower edge belongs to the bin), 0.95 and 1 -> bin 9.
  h.add(mapOf({0.05f, 0.1f, 0.55f, 0.95f, 1.0f}));
  EXPECT_EQ(h.pixels(), 5);
  EXPECT_DOUBLE_EQ(h.share(0), 20.0);
  EXPECT_DOUBLE_EQ(h.share(1), 20.0);
  EXPECT_DOUBLE_EQ(h.share(5), 20.0);
  EXPECT_DOUBLE_EQ(h.share(9), 40.0);
  EXPECT_DOUBLE_EQ(h.shareBelow(0.1), 20.0);
  EXPECT_DOUBLE_EQ(h.shareAbove(0.9), 40.0);
  EXPECT_DOUBLE_EQ(h.shareBelow(0.6), 60.0);
  // (0.05 + 0.1 + 0.55 + 0.95 + 1) / 5, the floats' sum in double.
  EXPECT_NEAR(h.mean(), 0.53, 1e-7);
}

TEST(EvalAttention, OutOfRangeClampsAndNansAreCountedApart) {
  AttentionHistogram h;
  h.add(mapOf({-0.5f, 1.5f, std::numeric_limits<float>::quiet_NaN()}));
  EXPECT_EQ(h.pixels(), 3);
  EXPECT_EQ(h.nans(), 1);
  EXPECT_NEAR(h.share(0), 100.0 / 3, 1e-12);
  EXPECT_NEAR(h.share(9), 100.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(h.mean(), 0.5);  // of the two numbers
  EXPECT_NE(describe(h).find("NaN: 1 px"), std::string::npos) << describe(h);
}

TEST(EvalAttention, SumsOverPairs) {
  AttentionHistogram a, b;
  a.add(mapOf({0.0f, 0.0f, 0.0f}));
  b.add(mapOf({0.99f}));
  a += b;
  EXPECT_EQ(a.pixels(), 4);
  EXPECT_DOUBLE_EQ(a.shareBelow(0.1), 75.0);
  EXPECT_DOUBLE_EQ(a.shareAbove(0.9), 25.0);
}

TEST(EvalAttention, RejectsAMapThatIsNotOneFloatChannel) {
  AttentionHistogram h;
  EXPECT_THROW(h.add(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST(EvalAttention, TableLines) {
  EvalRun run;
  PairScore p;
  p.stem = "aloe";
  p.banet.counts = {4, 4.0, 1, 0, 0, 0};
  p.banet.metrics = metricsOf(p.banet.counts);
  p.attention.emplace();
  p.attention->add(mapOf({0.0f, 0.25f, 0.25f, 0.95f}));
  run.pairs.push_back(p);
  run.banet.pixel_weighted = p.banet.metrics;
  run.banet.mean_of_pairs = p.banet.metrics;
  run.attention = *p.attention;
  const std::string table = formatTable(run, true);
  for (const char* text : {"Attention map A", "\naloe   mean 0.362; < 0.1: 25.0 %, > 0.9: 25.0 %",
                           " 25.0 0.0 50.0 0.0", "\nall "})
    EXPECT_NE(table.find(text), std::string::npos) << text << " missing in\n" << table;
  EXPECT_EQ(formatTable(run, false).find("\naloe "), std::string::npos);
}

}  // namespace
}  // namespace banet::eval
