#include "eval/progress.h"

#include <unistd.h>

#include <cmath>

namespace banet::eval {

Progress::Progress(int total, Style style, std::FILE* out)
    : total_(total), style_(style), out_(out) {
  if (style_ == Style::kBar) std::fprintf(out_, "%s", barText(0, total_, -1).c_str());
}

Progress::Style Progress::styleFor(std::FILE* out, bool quiet) {
  if (quiet) return Style::kSilent;
  return ::isatty(::fileno(out)) ? Style::kBar : Style::kLines;
}

std::string Progress::barText(int done, int total, double eta_s) {
  constexpr int kWidth = 30;
  const int filled = total > 0 ? done * kWidth / total : kWidth;
  std::string text = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] " +
                     std::to_string(done) + "/" + std::to_string(total) + " pairs";
  if (eta_s >= 0) text += ", ETA " + std::to_string(std::lround(eta_s)) + " s";
  return text;
}

void Progress::pairDone(const std::string& summary) {
  ++done_;
  if (style_ == Style::kLines) {
    std::fprintf(out_, "[%d/%d] %s\n", done_, total_, summary.c_str());
  } else if (style_ == Style::kBar) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = elapsed / done_ * (total_ - done_);
    // "\r" redraws the line; the trailing spaces clear a longer previous ETA.
    std::fprintf(out_, "\r%s   ", barText(done_, total_, eta).c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (style_ == Style::kBar) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace banet::eval
