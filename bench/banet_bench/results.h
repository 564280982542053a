// What banet_bench measures, as plain data: filled by measure.cpp / peak.cpp / startup.cpp,
// written by report.cpp (table, JSON) and plot.cpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace banet::bench {

struct PeakResult {
  double fma_gflops = 0;  // best over the vector widths tried, 2 FLOPs per multiply-add
  int fma_vector_width = 0;
  double copy_gbps = 0;  // bytes read + written per second, 10^9
  double triad_gbps = 0;
  double bandwidth_gbps() const { return copy_gbps > triad_gbps ? copy_gbps : triad_gbps; }
  std::uint64_t stream_bytes = 0;  // size of each streamed array
};

// One process's start-up: Runtime construction (PoCL platform init on the first one),
// Network::load (reads, checks, folds and uploads the weights, builds the programs its ops
// need) and the first compute() (allocates the tensors, builds what is left, runs once).
struct StartupPhase {
  double runtime_ms = 0;
  double load_ms = 0;
  double first_compute_ms = 0;
  std::size_t program_builds = 0;
  std::size_t programs_loaded = 0;  // from BANet-CL's kernel cache (cache_dir)
  double total_ms() const { return runtime_ms + load_ms + first_compute_ms; }
};

// A start-up measured in a child process (startup.h); error says why it gave no numbers.
struct ProbedPhase {
  StartupPhase phase;
  bool measured = false;
  std::string error;
};

struct StartupResult {
  bool measured = true;  // false with --no-startup: nothing below holds a number
  std::string pocl_cache_dir;
  std::string kernel_cache_dir;
  StartupPhase cold;  // this process, empty POCL_CACHE_DIR and kernel cache (filling both)
  ProbedPhase warm;   // a second process on the PoCL cache the first one filled
  // A third process on an empty POCL_CACHE_DIR with the filled kernel cache: what
  // BANet-CL's cache alone saves, as on a driver that keeps no cache of its own.
  ProbedPhase kernel_cache;
  ProbedPhase both_caches;     // a fourth on both: a second run of an application on PoCL
  double weights_read_ms = 0;  // SafeTensors::fromFile alone
  double reload_ms = 0;        // a second load() in the same Runtime: every program cached
};

// Where launch times come from (runtime::TimingSource by name): "device" (profiling
// events), "host" (the host clock around each launch, waited for: the driver's timestamps
// are implausible, as rusticl's), "n/a" (no usable time), "mixed" (launches of both kinds).
std::string timingSourceText(const std::string& source);  // "device timestamps", ...

struct KernelStat {
  std::string kernel, label, stage, layer_kind;
  std::string variant;    // the program's specialisation macros ("ACT=2 KSIZE=3 STRIDE=1")
  std::string config;     // the resolved KernelConfig's name ("f32_cb4_img_mad_gpu")
  std::string precision;  // "fp32", "fp16-storage", "fp16", "fp16-emulated"
  std::string storage;    // "buffer", "image"
  std::string timing_source = "n/a";  // "device", "host", "n/a"
  std::size_t global[3] = {1, 1, 1}, local[3] = {1, 1, 1};
  std::size_t dims = 1;
  double median_ms = NAN;  // over the runs with a known time; NaN when none had one
  double macs = 0;         // multiply-accumulates of the layer (0 for data movement)
  double bytes = 0;  // estimate: every input, residual and weight read once, output written once
  // NaN with the time unknown.
  double gflops() const {
    return std::isnan(median_ms) ? NAN : median_ms > 0 ? 2 * macs / (median_ms * 1e6) : 0;
  }
  double gbps() const {
    return std::isnan(median_ms) ? NAN : median_ms > 0 ? bytes / (median_ms * 1e6) : 0;
  }
};

struct StageStat {
  std::string name;
  double ms = 0;  // sum of the median kernel times of the stage; NaN if one is unknown
  double macs = 0;
  std::size_t launches = 0;
};

struct SizeResult {
  int width = 0, height = 0, padded_width = 0, padded_height = 0;
  std::vector<double> wall_ms;  // one compute() per run: upload, every launch, one wait, read-back
  double median_ms = 0, min_ms = 0, max_ms = 0;
  double kernel_sum_ms = 0;           // sum of the median kernel times; NaN if one is unknown
  std::string timing_source = "n/a";  // of the kernel times: "device", "host", "n/a", "mixed"
  double macs = 0;
  std::vector<KernelStat> kernels;          // in launch order
  std::vector<StageStat> stages;            // in pass order
  std::uint64_t tensor_bytes = 0;           // Network::tensorBytes at this size
  std::uint64_t unshared_tensor_bytes = 0;  // one buffer per tensor (what the plan replaced)
  std::uint64_t allocated_bytes = 0;  // Runtime::allocatedBytes growth when the size was set up
  std::string name() const { return std::to_string(width) + "x" + std::to_string(height); }
};

struct BenchResult {
  std::string device, config, model;
  std::string config_spec;            // --config (RuntimeOptions::config), "" if none
  std::string fusion;                 // --fusion: which expansions ran fused
  std::string timing_source = "n/a";  // over every size: "device", "host", "n/a", "mixed"
  int warmup = 0, runs = 0;
  PeakResult peak;
  StartupResult startup;
  std::uint64_t weight_bytes = 0;  // Runtime::allocatedBytes growth during load()
  std::vector<SizeResult> sizes;
};

}  // namespace banet::bench
