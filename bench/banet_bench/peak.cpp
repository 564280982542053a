#include "bench/banet_bench/peak.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace banet::bench {

namespace {

constexpr int kRepeats = 3;

// Best (smallest) time of `kRepeats` launches, device or host clock (whichever the runtime
// believes); launches without a usable time are skipped, and a driver whose first batch
// is discarded gets one more round, now timed on the host. NaN when none was usable.
double bestMs(runtime::Runtime& rt, const runtime::Kernel& kernel, runtime::Range global,
              runtime::Range local) {
  double best = NAN;
  for (int r = 0; r < kRepeats + 1; ++r) {
    if (r == kRepeats && !std::isnan(best)) break;
    rt.launch(kernel, global, local, kernel.name());
    for (const auto& rec : rt.takeLaunchRecords())
      if (rec.source != runtime::TimingSource::kNone && std::isfinite(rec.milliseconds))
        best = std::isnan(best) ? rec.milliseconds : std::min(best, rec.milliseconds);
  }
  return best;
}

}  // namespace

PeakResult measurePeak(runtime::Runtime& rt) {
  PeakResult peak;
  const KernelConfig config{Precision::kF32, 4};  // peak.cl uses no storage macros
  // FMA: enough work-items to fill every compute unit many times over.
  const std::size_t items = 64 * 1024, local = 64;
  const int iterations = 1024;
  runtime::Buffer out = rt.allocate(items * 16 * sizeof(float));
  for (int vec : {1, 4, 8, 16}) {
    runtime::Kernel k = rt.kernel("peak", "peak_fma", config, KernelDefines{{"PEAK_VEC", vec}});
    k.setArgs(out, iterations, 0.999f, 0.001f);
    rt.launch(k, runtime::Range(items), runtime::Range(local));  // compiles lazily on some drivers
    rt.takeLaunchRecords();
    const double ms = bestMs(rt, k, runtime::Range(items), runtime::Range(local));
    const double flops = 2.0 * 8 * vec * static_cast<double>(iterations) * items;
    const double gflops = flops / (ms * 1e6);
    if (gflops > peak.fma_gflops) {
      peak.fma_gflops = gflops;
      peak.fma_vector_width = vec;
    }
  }
  // Bandwidth: arrays well beyond the last-level cache of CPUs, within any GPU's max alloc.
  const std::size_t want = 64u << 20;
  const std::size_t bytes =
      std::min<std::size_t>(want, rt.device().max_alloc_bytes / 2) & ~std::size_t(63);
  peak.stream_bytes = bytes;
  const int n4 = static_cast<int>(bytes / 16);
  runtime::Buffer a = rt.allocate(bytes), b = rt.allocate(bytes), c = rt.allocate(bytes);
  runtime::Kernel copy = rt.kernel("peak", "peak_copy", config);
  copy.setArgs(b, a, n4);
  rt.launch(copy, runtime::Range(n4), runtime::Range(local));
  rt.takeLaunchRecords();
  peak.copy_gbps =
      2.0 * bytes / (bestMs(rt, copy, runtime::Range(n4), runtime::Range(local)) * 1e6);
  runtime::Kernel triad = rt.kernel("peak", "peak_triad", config);
  triad.setArgs(b, c, a, 3.0f, n4);
  rt.launch(triad, runtime::Range(n4), runtime::Range(local));
  rt.takeLaunchRecords();
  peak.triad_gbps =
      3.0 * bytes / (bestMs(rt, triad, runtime::Range(n4), runtime::Range(local)) * 1e6);
  return peak;
}

PeakResult betterOf(const PeakResult& a, const PeakResult& b) {
  PeakResult r = a.fma_gflops >= b.fma_gflops ? a : b;
  r.copy_gbps = std::max(a.copy_gbps, b.copy_gbps);
  r.triad_gbps = std::max(a.triad_gbps, b.triad_gbps);
  return r;
}

}  // namespace banet::bench
