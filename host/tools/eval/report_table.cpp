#include "eval/report_table.h"

#include <algorithm>
#include <cstdio>

namespace banet::eval {
namespace {

// Width of the metric part of one method's columns (must match metricCells).
constexpr int kBanetWidth = 44;
constexpr int kSgbmWidth = 51;

std::string padded(const std::string& text, int width) {
  return text + std::string(std::max<int>(0, width - static_cast<int>(text.size())), ' ');
}

std::string metricCells(const Metrics& m, double ms, const double* density) {
  char text[128];
  int n = std::snprintf(text, sizeof text, " %7.3f %6.2f %6.2f %6.2f %6.2f", m.epe, m.bad1, m.bad2,
                        m.bad3, m.d1);
  if (density != nullptr) n += std::snprintf(text + n, sizeof text - n, " %6.1f", *density);
  std::snprintf(text + n, sizeof text - n, " %8.1f", ms);
  return text;
}

std::string row(const std::string& label, int label_width, long long valid, const Metrics& banet,
                double banet_ms, const Metrics* sgbm, double sgbm_ms, const double* density) {
  char count[32];
  std::snprintf(count, sizeof count, "%10lld", valid);
  std::string line =
      padded(label, label_width) + count + " |" + metricCells(banet, banet_ms, nullptr);
  if (sgbm != nullptr) line += " |" + metricCells(*sgbm, sgbm_ms, density);
  return line + "\n";
}

}  // namespace

std::string formatTable(const EvalRun& run, bool per_pair) {
  int label_width = 6;
  for (const PairScore& p : run.pairs)
    label_width = std::max(label_width, static_cast<int>(p.stem.size()) + 2);
  const bool sgbm = run.sgbm.has_value();

  std::string text = padded("", label_width + 10) + " | " + padded("BANet-2D", kBanetWidth - 1);
  if (sgbm) text += " | OpenCV StereoSGBM (invalid filled)";
  text += "\n" + padded("pair", label_width) +
          "  known px |     EPE  bad-1  bad-2  bad-3     D1       ms";
  if (sgbm) text += " |     EPE  bad-1  bad-2  bad-3     D1  dense       ms";
  text +=
      "\n" + std::string(label_width + 12 + kBanetWidth + (sgbm ? kSgbmWidth + 2 : 0), '-') + "\n";

  if (per_pair)
    for (const PairScore& p : run.pairs) {
      const Metrics* s = p.sgbm ? &p.sgbm->metrics : nullptr;
      text += row(p.stem, label_width, p.banet.metrics.valid, p.banet.metrics, p.banet.milliseconds,
                  s, p.sgbm ? p.sgbm->milliseconds : 0, p.sgbm ? &p.sgbm->density : nullptr);
    }
  const MethodTotals& b = run.banet;
  const MethodTotals* g = sgbm ? &*run.sgbm : nullptr;
  text += row("all", label_width, b.pixel_weighted.valid, b.pixel_weighted, b.mean_milliseconds,
              g ? &g->pixel_weighted : nullptr, g ? g->mean_milliseconds : 0,
              g ? &g->mean_density : nullptr);
  text += row("mean", label_width, b.mean_of_pairs.valid, b.mean_of_pairs, b.mean_milliseconds,
              g ? &g->mean_of_pairs : nullptr, g ? g->mean_milliseconds : 0,
              g ? &g->mean_density : nullptr);
  text +=
      "EPE in px; bad-N: % of known pixels with error > N px; D1: % with error > 3 px and "
      "> 5 % of gt.\nall: pixel-weighted over the known pixels of every pair; mean: mean of "
      "the per-pair values; ms: per pair";
  if (sgbm) text += "; dense: % of pixels SGBM matched before filling";
  text += ".\n";
  return text;
}

}  // namespace banet::eval
