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

std::string trialLine(const std::string& label, int label_width, const std::string& what,
                      const Metrics& m, double density, const std::string& note) {
  char text[160];
  std::snprintf(text, sizeof text, " %-34s %7.3f %6.2f %6.2f %6.1f", what.c_str(), m.epe, m.bad1,
                m.bad2, density);
  return padded(label, label_width) + text + (note.empty() ? "" : "  " + note) + "\n";
}

std::string pairTrials(const PairScore& p, int label_width) {
  std::string text;
  for (size_t i = 0; i < p.sgbm_trials.size(); ++i) {
    const SgbmTrial& t = p.sgbm_trials[i];
    text += trialLine(p.stem, label_width, sgbmLabel(t.parameters), t.score.metrics,
                      t.score.density, static_cast<int>(i) == p.sgbm_chosen ? "chosen" : "");
  }
  return text;
}

std::string overallTrials(const EvalRun& run, int label_width) {
  std::string text;
  for (size_t i = 0; i < run.sgbm_candidates.size(); ++i) {
    const SgbmCandidateTotals& c = run.sgbm_candidates[i];
    std::string note = "chosen on " + std::to_string(c.pairs_won) + " of " +
                       std::to_string(run.pairs.size()) + " pair(s)";
    if (static_cast<int>(i) == run.sgbm_best_overall) note += ", lowest EPE overall";
    text += trialLine("all", label_width, c.label, c.pixel_weighted, c.mean_density, note);
  }
  return text;
}

// --sgbm auto: every configuration tried, per pair (with per_pair or a single pair) and
// over all pairs, so the SGBM column's choice can be checked.
std::string sgbmTrialsTable(const EvalRun& run, bool per_pair, int label_width) {
  std::string text =
      "\nStereoSGBM configurations tried (--sgbm auto): on each pair the lowest EPE is "
      "chosen and is its SGBM row above.\n" +
      padded("pair", label_width) + " " + padded("configuration", 34) +
      "     EPE  bad-1  bad-2  dense\n";
  if (per_pair || run.pairs.size() == 1)
    for (const PairScore& p : run.pairs) text += pairTrials(p, label_width);
  text += overallTrials(run, label_width);
  return text + "dense: % of pixels matched before filling; all: pixel-weighted.\n";
}

// --attention: A per pair (with per_pair) and over all pairs' pixels.
std::string attentionTable(const EvalRun& run, bool per_pair, int label_width) {
  std::string text =
      "\nAttention map A (--attention; near 1: the detail branch, near 0: the smooth one):\n" +
      padded("pair", label_width) + " % of pixels per tenth of [0, 1]\n";
  if (per_pair)
    for (const PairScore& p : run.pairs)
      text += padded(p.stem, label_width) + " " + describe(*p.attention) + "\n";
  return text + padded("all", label_width) + " " + describe(*run.attention) + "\n";
}

}  // namespace

std::string formatTable(const EvalRun& run, bool per_pair) {
  int label_width = 6;
  for (const PairScore& p : run.pairs)
    label_width = std::max(label_width, static_cast<int>(p.stem.size()) + 2);
  const bool sgbm = run.sgbm.has_value();

  std::string text =
      padded("", label_width + 10) + " | " + padded(run.info.network, kBanetWidth - 1);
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
  if (!run.sgbm_candidates.empty()) text += sgbmTrialsTable(run, per_pair, label_width);
  if (run.attention) text += attentionTable(run, per_pair, label_width);
  return text;
}

}  // namespace banet::eval
