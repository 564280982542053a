// banet_bench: where one BANet-2D forward pass spends its time, per size: whole-network
// wall time, every kernel launch against the peaks this run measures, the paper's six
// stages, start-up and device memory. Table on stdout, everything in --json, the
// breakdown drawn by --plot. Usage: banet_bench --help. The numbers behind
// docs/performance.md.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bench/banet_bench/measure.h"
#include "bench/banet_bench/options.h"
#include "bench/banet_bench/pass_server.h"
#include "bench/banet_bench/peak.h"
#include "bench/banet_bench/plot.h"
#include "bench/banet_bench/report.h"
#include "bench/banet_bench/startup.h"
#include "bench/banet_bench/stream.h"

namespace {

using namespace banet;
using namespace banet::bench;

double timeMs(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The second process of the warm start-up: the same phases, one line of JSON.
int startupProbe(const BenchOptions& options) {
  const std::string pocl_dir = options.fresh_pocl_cache ? useFreshPoclCache() : std::string();
  const Session s = startSession(options, options.sizes.front());
  std::printf("%s\n", phaseJson(s.startup).c_str());
  if (!pocl_dir.empty()) removeTempDir(pocl_dir);
  return 0;
}

runtime::RuntimeOptions profilingOptions(const BenchOptions& options) {
  runtime::RuntimeOptions ro;
  ro.device = options.device;
  ro.profiling = true;
  return ro;
}

int peakOnly(const BenchOptions& options) {
  runtime::Runtime rt(profilingOptions(options));
  const PeakResult p = measurePeak(rt);
  std::printf("%s: FMA %.1f GFLOP/s (float%d), copy %.1f GB/s, triad %.1f GB/s (%s)\n",
              rt.device().name.c_str(), p.fma_gflops, p.fma_vector_width, p.copy_gbps, p.triad_gbps,
              rt.hostTiming() ? "host clock" : "device timestamps");
  return 0;
}

int runStream(const BenchOptions& options) {
  std::vector<StreamResult> results;
  for (const auto& [w, h] : options.sizes) {
    std::fprintf(stderr, "stream %dx%d: %d frames synchronous, then asynchronous...\n", w, h,
                 options.stream);
    results.push_back(measureStream(options, w, h));
  }
  printStream(results);
  if (!options.json_path.empty()) {
    std::ofstream f(options.json_path);
    f << streamJson(results).dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + options.json_path);
  }
  for (const StreamResult& r : results)
    if (r.mismatches != 0 || r.out_of_order != 0) return 1;
  return 0;
}

// The start-up with empty caches in this process, then in three probe processes (the
// PoCL cache filled, the kernel cache alone, both); leaves POCL_CACHE_DIR fresh and filled.
Session coldStartup(const BenchOptions& options, StartupResult& st) {
  st.pocl_cache_dir = useFreshPoclCache();
  st.kernel_cache_dir = freshTempDir("kernels");
  std::fprintf(stderr, "start-up with an empty PoCL cache (%s) and kernel cache (%s)...\n",
               st.pocl_cache_dir.c_str(), st.kernel_cache_dir.c_str());
  BenchOptions cold_options = options;
  cold_options.kernel_cache_dir = st.kernel_cache_dir;
  Session s = startSession(cold_options, options.sizes.front());
  st.cold = s.startup;
  const auto first = options.sizes.front();
  const std::string kernel_cache = "--kernel-cache " + shellQuote(st.kernel_cache_dir);
  std::fprintf(stderr, "start-up in a second process on the filled PoCL cache...\n");
  st.warm = runStartupProbe(options, first, "");
  std::fprintf(stderr, "... in a third on an empty PoCL cache and the filled kernel cache...\n");
  st.kernel_cache = runStartupProbe(options, first, "--fresh-pocl-cache " + kernel_cache);
  std::fprintf(stderr, "... in a fourth on both filled caches...\n");
  st.both_caches = runStartupProbe(options, first, kernel_cache);
  return s;
}

int runBench(const BenchOptions& options) {
  BenchResult result;
  result.model = options.model;
  result.warmup = options.warmup;
  result.runs = options.runs;
  if (!options.plot_path.empty() && !plotAvailable())
    throw std::invalid_argument("--plot needs OpenCV, which this build did not find");

  StartupResult& st = result.startup;
  st.measured = !options.no_startup;
  Session s = st.measured ? coldStartup(options, st) : startSession(options, options.sizes.front());
  if (st.measured) {
    std::unique_ptr<model::SafeTensors> weights;
    st.weights_read_ms = timeMs([&] {
      weights = std::make_unique<model::SafeTensors>(model::SafeTensors::fromFile(options.model));
    });
    st.reload_ms = timeMs([&] { model::Network::load(*s.rt, options.model, s.net->config()); });
  }
  result.device = s.rt->device().name;
  result.config = s.net->config().name();
  result.config_spec = options.config;
  result.fusion = model::expandFusionName(options.fusion);
  result.weight_bytes = s.weight_bytes;

  // The peaks before and after the network passes, the better of each kept: a machine
  // shared with other work makes single short measurements low.
  runtime::Runtime peak_rt(profilingOptions(options));
  std::fprintf(stderr, "peak FMA and bandwidth...\n");
  const PeakResult before = measurePeak(peak_rt);
  for (const auto& [w, h] : options.sizes) {
    std::fprintf(stderr, "%dx%d: %d warm-up + %d timed passes...\n", w, h, options.warmup,
                 options.runs);
    result.sizes.push_back(measureSize(s, w, h, options.warmup, options.runs));
    const std::string& source = result.sizes.back().timing_source;
    result.timing_source =
        result.sizes.size() == 1 || result.timing_source == source ? source : "mixed";
  }
  std::fprintf(stderr, "peak FMA and bandwidth again...\n");
  result.peak = betterOf(before, measurePeak(peak_rt));
  if (st.measured) {
    removeTempDir(st.pocl_cache_dir);
    removeTempDir(st.kernel_cache_dir);
  }

  printTable(stdout, result);
  if (!options.json_path.empty()) {
    std::ofstream f(options.json_path);
    f << toJson(result).dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + options.json_path);
  }
  if (!options.plot_path.empty()) writePlot(result, options.plot_path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const BenchOptions options = parseOptions(argc, argv);
    if (options.help) {
      printUsage();
      return 0;
    }
    if (options.peak_only) return peakOnly(options);
    if (options.stream > 0) return runStream(options);
    if (options.pass_per_line) return servePasses(options, std::cin, stdout);
    return options.startup_probe ? startupProbe(options) : runBench(options);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "banet_bench: %s (try --help)\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "banet_bench: %s\n", e.what());
    return 1;
  }
}
