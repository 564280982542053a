#include "bench/banet_bench/report.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace banet::bench {

std::string timingSourceText(const std::string& source) {
  if (source == "device") return "device timestamps";
  if (source == "host") return "host clock (each launch waited for)";
  if (source == "mixed") return "device timestamps and host clock (mixed)";
  return "n/a (no usable launch times)";
}

namespace {

using nlohmann::json;

double pct(double value, double peak) {
  return std::isnan(value) ? NAN : peak > 0 ? 100.0 * value / peak : 0;
}

// The larger of two percentages, NaN when either is unknown (its time is).
double larger(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? NAN : std::max(a, b);
}

// A time (or a rate from it) as a JSON number, null when unknown.
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

// printf of `format` with `v`, or "n/a" right-aligned in `width` when v is not finite.
std::string cell(const char* format, double v, int width) {
  char text[64];
  if (std::isfinite(v))
    std::snprintf(text, sizeof text, format, v);
  else
    std::snprintf(text, sizeof text, "%*s", width, "n/a");
  return text;
}

// Slowest first; unknown times last.
bool slower(const KernelStat* a, const KernelStat* b) {
  const double x = std::isnan(a->median_ms) ? -INFINITY : a->median_ms;
  const double y = std::isnan(b->median_ms) ? -INFINITY : b->median_ms;
  return x > y;
}

json range(const std::size_t (&r)[3], std::size_t dims) {
  json a = json::array();
  for (std::size_t d = 0; d < dims; ++d) a.push_back(r[d]);
  return a;
}

json phase(const StartupPhase& p) {
  return {{"runtime_ms", p.runtime_ms},
          {"load_ms", p.load_ms},
          {"first_compute_ms", p.first_compute_ms},
          {"total_ms", p.total_ms()},
          {"program_builds", p.program_builds},
          {"programs_loaded", p.programs_loaded}};
}

json probed(const ProbedPhase& p) {
  return p.measured ? phase(p.phase) : json(nullptr);
}

void printPhase(std::FILE* out, const char* label, const StartupPhase& p) {
  std::fprintf(out,
               "start-up, %s: runtime %.0f ms + load %.0f ms + first compute %.0f ms; %zu "
               "program(s) compiled, %zu loaded from the kernel cache\n",
               label, p.runtime_ms, p.load_ms, p.first_compute_ms, p.program_builds,
               p.programs_loaded);
}

void printProbed(std::FILE* out, const char* label, const ProbedPhase& p) {
  if (p.measured)
    printPhase(out, label, p.phase);
  else
    std::fprintf(out, "start-up, %s: not measured (%s)\n", label, p.error.c_str());
}

std::string sizeText(const std::size_t (&r)[3], std::size_t dims) {
  std::string s;
  for (std::size_t d = 0; d < dims; ++d) s += (d ? "x" : "") + std::to_string(r[d]);
  return s;
}

}  // namespace

json toJson(const BenchResult& b) {
  const StartupResult& st = b.startup;
  json j;
  j["device"] = b.device;
  j["config"] = b.config;
  j["config_spec"] = b.config_spec;
  j["fusion"] = b.fusion;
  j["timing_source"] = b.timing_source;
  j["model"] = b.model;
  j["warmup"] = b.warmup;
  j["runs"] = b.runs;
  j["peak"] = {{"fma_gflops", b.peak.fma_gflops},
               {"fma_vector_width", b.peak.fma_vector_width},
               {"copy_gbps", b.peak.copy_gbps},
               {"triad_gbps", b.peak.triad_gbps},
               {"bandwidth_gbps", b.peak.bandwidth_gbps()},
               {"stream_bytes", b.peak.stream_bytes}};
  if (!st.measured) {
    j["startup"] = nullptr;  // --no-startup
  } else {
    j["startup"] = {{"pocl_cache_dir", st.pocl_cache_dir},
                    {"cold", phase(st.cold)},
                    {"warm", probed(st.warm)},
                    {"warm_error", st.warm.error},
                    {"kernel_cache_dir", st.kernel_cache_dir},
                    {"kernel_cache", probed(st.kernel_cache)},
                    {"kernel_cache_error", st.kernel_cache.error},
                    {"both_caches", probed(st.both_caches)},
                    {"both_caches_error", st.both_caches.error},
                    {"program_build_ms_estimate",
                     st.warm.measured ? st.cold.total_ms() - st.warm.phase.total_ms() : 0.0},
                    {"weights_read_ms", st.weights_read_ms},
                    {"model_load_ms", st.reload_ms}};
  }
  j["sizes"] = json::array();
  for (const SizeResult& s : b.sizes) {
    const std::string n = s.name();
    j["sizes"].push_back(n);
    j["network"][n] = {{"width", s.width},
                       {"height", s.height},
                       {"padded_width", s.padded_width},
                       {"padded_height", s.padded_height},
                       {"wall_ms", s.wall_ms},
                       {"median_ms", s.median_ms},
                       {"min_ms", s.min_ms},
                       {"max_ms", s.max_ms},
                       {"kernel_sum_ms", number(s.kernel_sum_ms)},
                       {"timing_source", s.timing_source},
                       {"launches", s.kernels.size()},
                       {"gflops", s.median_ms > 0 ? 2 * s.macs / (s.median_ms * 1e6) : 0.0}};
    j["macs"][n] = s.macs;
    j["memory"][n] = {{"weight_bytes", b.weight_bytes},
                      {"tensor_bytes", s.tensor_bytes},
                      {"unshared_tensor_bytes", s.unshared_tensor_bytes},
                      {"allocated_bytes_at_size", s.allocated_bytes},
                      {"peak_bytes_estimate", b.weight_bytes + s.allocated_bytes}};
    json stages = json::array();
    for (const StageStat& g : s.stages)
      stages.push_back({{"name", g.name},
                        {"ms", number(g.ms)},
                        {"share", number(s.kernel_sum_ms > 0           ? g.ms / s.kernel_sum_ms
                                         : std::isnan(s.kernel_sum_ms) ? NAN
                                                                       : 0.0)},
                        {"macs", g.macs},
                        {"launches", g.launches}});
    j["stages"][n] = stages;
    json kernels = json::array();
    for (const KernelStat& k : s.kernels)
      kernels.push_back({{"kernel", k.kernel},
                         {"layer", k.label},
                         {"layer_kind", k.layer_kind},
                         {"stage", k.stage},
                         {"variant", k.variant},
                         {"config", k.config},
                         {"precision", k.precision},
                         {"storage", k.storage},
                         {"global", range(k.global, k.dims)},
                         {"local", range(k.local, k.dims)},
                         {"timing_source", k.timing_source},
                         {"median_ms", number(k.median_ms)},
                         {"macs", k.macs},
                         {"gflops", number(k.gflops())},
                         {"bytes", k.bytes},
                         {"gbps", number(k.gbps())},
                         {"pct_peak_flops", number(pct(k.gflops(), b.peak.fma_gflops))},
                         {"pct_peak_bandwidth", number(pct(k.gbps(), b.peak.bandwidth_gbps()))},
                         {"pct_peak", number(larger(pct(k.gflops(), b.peak.fma_gflops),
                                                    pct(k.gbps(), b.peak.bandwidth_gbps())))}});
    j["kernels"][n] = kernels;
  }
  return j;
}

void printTable(std::FILE* out, const BenchResult& b, std::size_t top) {
  const StartupResult& st = b.startup;
  std::fprintf(out, "device: %s, config %s%s%s, fusion %s, model %s\n", b.device.c_str(),
               b.config.c_str(), b.config_spec.empty() ? "" : " from --config ",
               b.config_spec.c_str(), b.fusion.c_str(), b.model.c_str());
  std::fprintf(out, "kernel times: %s\n", timingSourceText(b.timing_source).c_str());
  std::fprintf(out, "peak: FMA %.1f GFLOP/s (float%d), copy %.1f GB/s, triad %.1f GB/s\n",
               b.peak.fma_gflops, b.peak.fma_vector_width, b.peak.copy_gbps, b.peak.triad_gbps);
  if (st.measured) {
    printPhase(out, "empty caches (this process)", st.cold);
    printProbed(out, "warm PoCL cache (2nd process)", st.warm);
    printProbed(out, "kernel cache only (3rd process, empty PoCL cache)", st.kernel_cache);
    printProbed(out, "both caches (4th process)", st.both_caches);
    std::fprintf(out,
                 "model load (programs cached in-process): %.0f ms (weights file read %.0f ms)\n",
                 st.reload_ms, st.weights_read_ms);
  } else {
    std::fprintf(out, "start-up: not measured (--no-startup)\n");
  }
  std::fprintf(out, "weights on device: %.1f MB\n\n", b.weight_bytes / 1e6);

  std::fprintf(out, "%-10s %-10s %9s %9s %9s %9s %9s %8s %10s %12s\n", "size", "padded", "median",
               "min", "max", "kernels", "GMAC", "GFLOP/s", "tensors", "unshared");
  for (const SizeResult& s : b.sizes)
    std::fprintf(out, "%-10s %-10s %7.1fms %7.1fms %7.1fms %s %9.2f %8.1f %8.0fMB %10.0fMB\n",
                 s.name().c_str(),
                 (std::to_string(s.padded_width) + "x" + std::to_string(s.padded_height)).c_str(),
                 s.median_ms, s.min_ms, s.max_ms, cell("%7.1fms", s.kernel_sum_ms, 9).c_str(),
                 s.macs / 1e9, 2 * s.macs / (s.median_ms * 1e6), s.tensor_bytes / 1e6,
                 s.unshared_tensor_bytes / 1e6);
  for (const SizeResult& s : b.sizes) {
    std::fprintf(out, "\n%s: stages (sum of median kernel times; %s)\n", s.name().c_str(),
                 timingSourceText(s.timing_source).c_str());
    std::fprintf(out, "  %-24s %10s %7s %9s %8s\n", "stage", "ms", "share", "GMAC", "GFLOP/s");
    for (const StageStat& g : s.stages) {
      const double share = s.kernel_sum_ms > 0           ? 100 * g.ms / s.kernel_sum_ms
                           : std::isnan(s.kernel_sum_ms) ? NAN
                                                         : 0;
      const double gflops = std::isnan(g.ms) ? NAN : g.ms > 0 ? 2 * g.macs / (g.ms * 1e6) : 0;
      std::fprintf(out, "  %-24s %s %s %9.3f %s\n", g.name.c_str(),
                   cell("%10.2f", g.ms, 10).c_str(), cell("%6.1f%%", share, 7).c_str(),
                   g.macs / 1e9, cell("%8.1f", gflops, 8).c_str());
    }
    std::vector<const KernelStat*> slow;
    for (const KernelStat& k : s.kernels) slow.push_back(&k);
    std::stable_sort(slow.begin(), slow.end(), slower);
    std::fprintf(out, "%s: %zu slowest of %zu launches (times: %s)\n", s.name().c_str(),
                 std::min(top, slow.size()), slow.size(),
                 timingSourceText(s.timing_source).c_str());
    std::fprintf(out, "  %-36s %-22s %-14s %-8s %-13s %-7s %8s %8s %8s %7s %7s  %s\n", "layer",
                 "kernel", "global", "local", "precision", "storage", "ms", "GMAC", "GFLOP/s",
                 "GB/s", "%peak", "variant");
    for (std::size_t i = 0; i < std::min(top, slow.size()); ++i) {
      const KernelStat& k = *slow[i];
      const double p =
          larger(pct(k.gflops(), b.peak.fma_gflops), pct(k.gbps(), b.peak.bandwidth_gbps()));
      std::fprintf(out, "  %-36s %-22s %-14s %-8s %-13s %-7s %s %8.3f %s %s %s  %s\n",
                   k.label.c_str(), k.kernel.c_str(), sizeText(k.global, k.dims).c_str(),
                   sizeText(k.local, k.dims).c_str(), k.precision.c_str(), k.storage.c_str(),
                   cell("%8.2f", k.median_ms, 8).c_str(), k.macs / 1e9,
                   cell("%8.1f", k.gflops(), 8).c_str(), cell("%7.1f", k.gbps(), 7).c_str(),
                   cell("%6.1f%%", p, 7).c_str(), k.variant.empty() ? "-" : k.variant.c_str());
    }
  }
}

}  // namespace banet::bench
