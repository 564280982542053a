// bench_core_speed: each CPU thread's multiply-add rate, window by window, to see whether a
// shared machine's cores run at one speed. On a VM a core can run at a fraction of its speed
// for minutes (shared with something outside the VM) while the guest sees no steal time;
// timings taken then are not comparable (docs/performance.md section 14).
// Usage: bench_core_speed [--threads N] [--seconds S] [--window-ms W]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  double seconds = 5.0;
  int window_ms = 250;
};

constexpr int kChains = 16;      // independent multiply-add chains: more than latency x ports
constexpr long kBatch = 100000;  // multiply-adds per chain between clock reads

// Per window, this thread's rate in G multiply-adds/s; the store to `sink` keeps the chains.
void measure(const Options& o, std::vector<double>* rates, volatile float* sink) {
  float acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = 1.0f + 1e-3f * static_cast<float>(i);
  const float mul = 0.999999f, add = 1e-7f;
  const auto window = std::chrono::milliseconds(o.window_ms);
  const auto end = Clock::now() + std::chrono::duration<double>(o.seconds);
  while (Clock::now() < end) {
    const auto t0 = Clock::now();
    long done = 0;
    while (Clock::now() - t0 < window) {
      for (long k = 0; k < kBatch; ++k)
        for (int i = 0; i < kChains; ++i) acc[i] = acc[i] * mul + add;
      done += kBatch * kChains;
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    rates->push_back(static_cast<double>(done) / s / 1e9);
  }
  float sum = 0.0f;
  for (float a : acc) sum += a;
  *sink = sum;
}

bool parse(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") return false;
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_core_speed: %s needs a value (try --help)\n", a.c_str());
      std::exit(2);
    }
    char* tail = nullptr;
    const double v = std::strtod(argv[++i], &tail);
    const bool bad = *tail != '\0' || v <= 0;
    if (a == "--threads" && !bad && v <= 1024)
      o->threads = static_cast<int>(v);
    else if (a == "--seconds" && !bad)
      o->seconds = v;
    else if (a == "--window-ms" && !bad)
      o->window_ms = static_cast<int>(v);
    else {
      std::fprintf(stderr, "bench_core_speed: bad option %s %s (try --help)\n", a.c_str(), argv[i]);
      std::exit(2);
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, &o)) {
    std::printf(
        "usage: bench_core_speed [--threads N] [--seconds S] [--window-ms W]\n"
        "Each of N threads (default: the hardware threads) runs 16 scalar multiply-add\n"
        "chains for S seconds (default 5) and reports its rate per W ms window (default\n"
        "250) in G multiply-adds/s, then per thread the median and the lowest window.\n"
        "Threads at one rate: the cores are equal now; one thread at a fraction of the\n"
        "others: that core is shared with something outside this process.\n");
    return 0;
  }
  std::vector<std::vector<double>> rates(o.threads);
  std::vector<float> sinks(o.threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < o.threads; ++t) pool.emplace_back(measure, o, &rates[t], &sinks[t]);
  for (auto& th : pool) th.join();

  std::size_t windows = rates[0].size();
  for (const auto& r : rates) windows = std::min(windows, r.size());
  std::printf("window  G multiply-adds/s per thread\n");
  for (std::size_t w = 0; w < windows; ++w) {
    std::printf("%6zu ", w);
    for (const auto& r : rates) std::printf(" %6.2f", r[w]);
    std::printf("\n");
  }
  for (int t = 0; t < o.threads; ++t) {
    std::vector<double> r = rates[t];
    std::sort(r.begin(), r.end());
    std::printf("thread %d: median %.2f, lowest %.2f G multiply-adds/s\n", t, r[r.size() / 2],
                r.front());
  }
  return 0;
}
