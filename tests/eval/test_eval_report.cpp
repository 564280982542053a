// The progress bar text and the table's rows and columns.
#include <gtest/gtest.h>

#include "eval/progress.h"
#include "eval/report_table.h"

namespace banet::eval {
namespace {

TEST(EvalProgress, BarText) {
  EXPECT_EQ(Progress::barText(12, 100, 40.4),
            "[###...........................] 12/100 pairs, ETA 40 s");
  EXPECT_EQ(Progress::barText(0, 3, -1), "[..............................] 0/3 pairs");
  EXPECT_EQ(Progress::barText(3, 3, 0), "[##############################] 3/3 pairs, ETA 0 s");
}

EvalRun runOfTwoPairs(bool sgbm) {
  EvalRun run;
  for (const char* stem : {"first", "second"}) {
    PairScore p;
    p.stem = stem;
    p.banet.counts = {4, 4.0, 1, 0, 0, 0};
    p.banet.metrics = metricsOf(p.banet.counts);
    if (sgbm) p.sgbm = p.banet;
    run.pairs.push_back(p);
  }
  run.banet.pixel_weighted = metricsOf({8, 8.0, 2, 0, 0, 0});
  run.banet.mean_of_pairs = run.banet.pixel_weighted;
  if (sgbm) run.sgbm = run.banet;
  return run;
}

TEST(EvalTable, RowsAndColumns) {
  const std::string table = formatTable(runOfTwoPairs(true), true);
  for (const char* text :
       {"BANet-2D", "StereoSGBM", "known px", "EPE", "bad-1", "bad-3", "D1", "dense", "\nfirst ",
        "\nsecond ", "\nall ", "\nmean ", "pixel-weighted", "1.000"})
    EXPECT_NE(table.find(text), std::string::npos) << text << " missing in\n" << table;
  const std::string totals_only = formatTable(runOfTwoPairs(false), false);
  EXPECT_EQ(totals_only.find("first"), std::string::npos) << totals_only;
  EXPECT_EQ(totals_only.find("SGBM"), std::string::npos) << totals_only;
  EXPECT_NE(totals_only.find("\nall "), std::string::npos) << totals_only;
}

}  // namespace
}  // namespace banet::eval
