// The SGBM fill rule (KITTI devkit background interpolation), SGBM on a shifted texture,
// and --sgbm auto: its six configurations, their numDisparities and the lowest-EPE choice.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "eval/evaluation.h"
#include "eval/sgbm_baseline.h"

namespace banet::eval {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

cv::Mat rowOf(std::initializer_list<float> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32FC1);
  int x = 0;
  for (float v : values) m.at<float>(0, x++) = v;
  return m;
}

void expectRow(const cv::Mat& m, int y, std::initializer_list<float> want) {
  int x = 0;
  for (float v : want) EXPECT_EQ(m.at<float>(y, x++), v) << "at (" << x - 1 << ", " << y << ")";
}

TEST(EvalSgbmFill, InnerGapTakesTheSmallerNeighbourBordersTheirOne) {
  const cv::Mat filled = fillInvalidDisparities(rowOf({kNan, 5, kNan, kNan, 3, 8, kNan, 9, kNan}));
  expectRow(filled, 0, {5, 5, 3, 3, 3, 8, 8, 9, 9});
}

TEST(EvalSgbmFill, EmptyRowsCopyTheNearestValidRow) {
  cv::Mat m(5, 2, CV_32FC1, cv::Scalar(kNan));
  m.at<float>(1, 1) = 4;  // row 1 becomes 4 4
  m.at<float>(4, 0) = 7;  // row 4 becomes 7 7
  const cv::Mat filled = fillInvalidDisparities(m);
  expectRow(filled, 0, {4, 4});  // above the first valid row
  expectRow(filled, 2, {4, 4});  // one below row 1, two above row 4
  expectRow(filled, 3, {7, 7});  // nearer row 4
}

TEST(EvalSgbmFill, NothingValidStaysInvalid) {
  const cv::Mat filled = fillInvalidDisparities(rowOf({kNan, kNan}));
  EXPECT_TRUE(std::isnan(filled.at<float>(0, 0)));
}

// Random texture shifted by 6 px: SGBM finds the shift where it can match (x >= the
// disparity range), leaves the left border invalid, and the fill carries 6 px there.
TEST(EvalSgbm, FindsTheShiftOfATexture) {
  constexpr int kShift = 6;
  cv::Mat left(48, 96, CV_8UC3);
  cv::RNG rng(1);
  rng.fill(left, cv::RNG::UNIFORM, 0, 256);
  cv::Mat right(left.size(), left.type());
  // right(x) = left(x + shift): the left pixel x matches the right pixel x - shift.
  for (int x = 0; x < left.cols; ++x)
    left.col(std::min(x + kShift, left.cols - 1)).copyTo(right.col(x));
  SgbmParameters p;
  p.num_disparities = 16;
  const SgbmResult r = runSgbm(left, right, p);
  ASSERT_EQ(r.raw.size(), left.size());
  // OpenCV leaves x < numDisparities - 1 unmatched, so at most (96 - 15) / 96 = 84 % dense.
  EXPECT_GT(r.density, 50.0);
  EXPECT_LE(r.density, 100.0 * (96 - 15) / 96 + 1e-9);
  EXPECT_TRUE(std::isnan(r.raw.at<float>(24, 0)));
  int near_shift = 0;
  for (int y = 0; y < r.filled.rows; ++y)
    for (int x = 0; x < r.filled.cols; ++x)
      near_shift += std::abs(r.filled.at<float>(y, x) - kShift) <= 1.f;
  // Noise matches all but a few pixels at the image border and the block edges; 90 % is a
  // margin that a wrong scale (/16) or a broken fill would miss by far.
  EXPECT_GT(near_shift, 0.9 * r.filled.total());
}

// A texture whose left view is the right one shifted by `shift` px, and its ground truth.
struct ShiftedPair {
  cv::Mat left, right, gt;
};

ShiftedPair shiftedTexture(int width, int height, int shift) {
  ShiftedPair pair;
  pair.left.create(height, width, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(pair.left, cv::RNG::UNIFORM, 0, 256);
  // Smooth the noise a little so that larger blocks and both modes all find a match.
  cv::GaussianBlur(pair.left, pair.left, cv::Size(3, 3), 0.8);
  pair.right.create(pair.left.size(), pair.left.type());
  for (int x = 0; x < width; ++x)
    pair.left.col(std::min(x + shift, width - 1)).copyTo(pair.right.col(x));
  pair.gt = cv::Mat(pair.left.size(), CV_32FC1, cv::Scalar(static_cast<float>(shift)));
  return pair;
}

// 96 px wide with the default 192 disparities: nothing to match, and no OpenCV abort.
TEST(EvalSgbm, ImageNarrowerThanTheRangeIsAllInvalid) {
  const cv::Mat image(40, 96, CV_8UC3, cv::Scalar(10, 20, 30));
  const SgbmResult r = runSgbm(image, image, SgbmParameters{});
  EXPECT_EQ(r.density, 0.0);
  EXPECT_TRUE(std::isnan(r.filled.at<float>(20, 50)));
}

TEST(EvalSgbmAuto, SixStandardConfigurations) {
  const std::vector<SgbmParameters> c = standardSgbmCandidates(112);
  ASSERT_EQ(c.size(), 6u);
  const int blocks[] = {3, 3, 5, 5, 7, 7};
  for (size_t i = 0; i < c.size(); ++i) {
    const int b = blocks[i];
    EXPECT_EQ(c[i].block_size, b);
    EXPECT_EQ(c[i].mode, i % 2 == 0 ? SgbmMode::kSgbm : SgbmMode::kHH);
    EXPECT_EQ(c[i].num_disparities, 112);
    EXPECT_EQ(c[i].min_disparity, 0);
    EXPECT_EQ(c[i].p1, 8 * 3 * b * b);
    EXPECT_EQ(c[i].p2, 32 * 3 * b * b);
    EXPECT_EQ(c[i].uniqueness_ratio, 10);
    EXPECT_EQ(c[i].speckle_window_size, 100);
    EXPECT_EQ(c[i].speckle_range, 2);
    EXPECT_TRUE(c[i].colour_input);
  }
  EXPECT_EQ(sgbmLabel(c[1]), "block 3, HH, 112 disparities");
}

TEST(EvalSgbmAuto, DisparitiesCoverTheMaximum) {
  EXPECT_EQ(disparitiesCovering(105.5), 112);  // Aloe at half size
  EXPECT_EQ(disparitiesCovering(0.5), 16);
  EXPECT_EQ(disparitiesCovering(112), 128);  // 112 itself must be searched
  EXPECT_EQ(disparitiesCovering(std::nan("")), 16);
  EXPECT_EQ(disparitiesCovering(5000), 1024);
}

TEST(EvalSgbmAuto, DisparitiesFromGroundTruthMaxDispOrOption) {
  cv::Mat gt(4, 4, CV_32FC1, cv::Scalar(20.f));
  gt.at<float>(1, 2) = 105.5f;
  gt.at<float>(2, 2) = kNan;  // unknown pixels do not count
  EvalOptions o;
  for (const SgbmParameters& p : sgbmConfigurationsFor(o, gt)) EXPECT_EQ(p.num_disparities, 112);
  o.max_disparity = 300;  // px as read; --scale 0.5 makes it 150
  o.scale = 0.5;
  EXPECT_EQ(sgbmConfigurationsFor(o, gt).front().num_disparities, 160);
  o.sgbm_disparities = 64;  // an explicit --sgbm-disparities wins
  EXPECT_EQ(sgbmConfigurationsFor(o, gt).back().num_disparities, 64);
  EXPECT_EQ(sgbmConfigurationsFor(o, gt).size(), 6u);
}

TEST(EvalSgbmAuto, FixedIsTheOneGreyConfiguration) {
  EvalOptions o;
  o.sgbm_choice = SgbmChoice::kFixed;
  const cv::Mat gt(4, 4, CV_32FC1, cv::Scalar(20.f));
  std::vector<SgbmParameters> c = sgbmConfigurationsFor(o, gt);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].num_disparities, 192);
  EXPECT_EQ(c[0].block_size, 5);
  EXPECT_EQ(c[0].mode, SgbmMode::kSgbm3Way);
  EXPECT_FALSE(c[0].colour_input);
  o.sgbm_disparities = 32;
  EXPECT_EQ(sgbmConfigurationsFor(o, gt)[0].num_disparities, 32);
}

SgbmTrial trialWithEpe(double epe) {
  SgbmTrial t;
  t.score.metrics.epe = epe;
  return t;
}

TEST(EvalSgbmAuto, LowestEpeWinsFirstOnATieNanNever) {
  EXPECT_EQ(lowestEpe(std::vector<SgbmTrial>{}), -1);
  EXPECT_EQ(lowestEpe({trialWithEpe(2.0), trialWithEpe(1.5), trialWithEpe(1.9)}), 1);
  EXPECT_EQ(lowestEpe({trialWithEpe(1.5), trialWithEpe(1.5)}), 0);
  EXPECT_EQ(lowestEpe({trialWithEpe(kNan), trialWithEpe(3.0), trialWithEpe(kNan)}), 1);
}

// All six run on a real (small) pair, are scored, and the chosen one has the lowest EPE.
TEST(EvalSgbmAuto, TriesAllSixAndTheBestFindsTheShift) {
  const ShiftedPair pair = shiftedTexture(96, 40, 5);
  EvalOptions o;
  const std::vector<SgbmParameters> configurations = sgbmConfigurationsFor(o, pair.gt);
  EXPECT_EQ(configurations.front().num_disparities, 16);  // gt max 5 px
  cv::Mat best_filled;
  const std::vector<SgbmTrial> trials =
      runSgbmTrials(pair.left, pair.right, pair.gt, configurations, &best_filled);
  ASSERT_EQ(trials.size(), 6u);
  const int chosen = lowestEpe(trials);
  for (const SgbmTrial& t : trials) {
    EXPECT_EQ(t.score.metrics.valid, 96 * 40);
    EXPECT_GT(t.score.density, 0.0);
    EXPECT_LE(t.score.density, 100.0);
    EXPECT_GE(t.score.metrics.epe, trials[chosen].score.metrics.epe);
  }
  EXPECT_LT(trials[chosen].score.metrics.epe, 0.5);
  // The map kept for the error picture is the chosen configuration's.
  ASSERT_EQ(best_filled.size(), pair.gt.size());
  EXPECT_DOUBLE_EQ(metricsOf(countErrors(best_filled, pair.gt)).epe,
                   trials[chosen].score.metrics.epe);
}

// Over pairs: each configuration's pixel-weighted totals and the pairs it won.
TEST(EvalSgbmAuto, CandidateTotalsCountTheWins) {
  std::vector<PairScore> pairs(2);
  for (int i = 0; i < 2; ++i) {
    for (SgbmParameters p : standardSgbmCandidates(16)) {
      SgbmTrial t;
      t.parameters = p;
      t.score.counts = {10, 10.0 * (p.block_size + i * (p.block_size == 7 ? -6 : 0)), 0, 0, 0, 0};
      t.score.metrics = metricsOf(t.score.counts);
      t.score.density = 50;
      pairs[i].sgbm_trials.push_back(t);
    }
    pairs[i].sgbm_chosen = lowestEpe(pairs[i].sgbm_trials);
  }
  // Pair 0: block 3 (EPE 3) wins; pair 1: block 7 (EPE 1) wins.
  EXPECT_EQ(pairs[0].sgbm_chosen, 0);
  EXPECT_EQ(pairs[1].sgbm_chosen, 4);
  const std::vector<SgbmCandidateTotals> totals = sgbmCandidateTotals(pairs);
  ASSERT_EQ(totals.size(), 6u);
  EXPECT_EQ(totals[0].label, "block 3, SGBM");
  EXPECT_EQ(totals[0].pairs_won, 1);
  EXPECT_EQ(totals[4].pairs_won, 1);
  EXPECT_EQ(totals[1].pairs_won, 0);
  EXPECT_DOUBLE_EQ(totals[4].pixel_weighted.epe, 4.0);  // (7 + 1) / 2
  EXPECT_DOUBLE_EQ(totals[0].pixel_weighted.epe, 3.0);
  EXPECT_EQ(lowestEpe(totals), 0);
  EXPECT_DOUBLE_EQ(totals[2].mean_density, 50.0);
}

}  // namespace
}  // namespace banet::eval
