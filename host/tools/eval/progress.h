// Progress of banet_eval on stderr: a bar redrawn in place on a terminal
// ("[#####.........] 12/100 pairs, ETA 40 s"), else one line per pair (logs stay readable).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace banet::eval {

class Progress {
 public:
  enum class Style { kBar, kLines, kSilent };

  Progress(int total, Style style, std::FILE* out = stderr);

  // The bar or the line "[done/total] summary" after a pair.
  void pairDone(const std::string& summary);
  // Ends the bar's line.
  void finish();

  // The bar text for `done` of `total` with `eta_s` seconds left (< 0: unknown yet).
  static std::string barText(int done, int total, double eta_s);

  // kBar when `out` is a terminal, kLines otherwise; kSilent with --quiet.
  static Style styleFor(std::FILE* out, bool quiet);

 private:
  int total_;
  int done_ = 0;
  Style style_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace banet::eval
