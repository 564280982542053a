#include "bench/banet_bench/options.h"

#include <cstdio>
#include <stdexcept>

#include "host/runtime/cl_error.h"
#include "host/runtime/kernel_config.h"

namespace banet::bench {

std::vector<std::pair<int, int>> defaultSizes() {
  return {{512, 512}, {960, 544}, {1248, 384}};
}

namespace {

int positive(const std::string& flag, const std::string& value, int minimum) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || n < minimum)
    throw std::invalid_argument(flag + " needs an integer >= " + std::to_string(minimum) +
                                ", got '" + value + "'");
  return n;
}

std::pair<int, int> size(const std::string& value) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(value.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0)
    throw std::invalid_argument("--size needs WxH with positive W and H, got '" + value + "'");
  return {w, h};
}

}  // namespace

BenchOptions parseOptions(int argc, char** argv) {
  BenchOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
      continue;
    }
    if (a == "--peak-only") {
      o.peak_only = true;
      continue;
    }
    if (a == "--startup-probe") {
      o.startup_probe = true;
      continue;
    }
    if (a == "--fresh-pocl-cache") {
      o.fresh_pocl_cache = true;
      continue;
    }
    if (i + 1 >= argc)
      throw std::invalid_argument("unknown argument or missing value: '" + a + "'");
    const std::string v = argv[++i];
    if (a == "--model") {
      o.model = v;
    } else if (a == "--size") {
      o.sizes.push_back(size(v));
    } else if (a == "--warmup") {
      o.warmup = positive(a, v, 0);
    } else if (a == "--runs") {
      o.runs = positive(a, v, 1);
    } else if (a == "--json") {
      o.json_path = v;
    } else if (a == "--plot") {
      o.plot_path = v;
    } else if (a == "--device") {
      o.device = v;
    } else if (a == "--config") {
      try {
        (void)parseConfigSpec(v, {});  // the syntax, before any temporary directory exists
      } catch (const Error& e) {
        throw std::invalid_argument(std::string("--config: ") + e.what());
      }
      if (v.empty()) throw std::invalid_argument("--config needs a spec, e.g. gpu or cb=8");
      o.config = v;
    } else if (a == "--kernel-cache") {
      o.kernel_cache_dir = v;
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  if (o.sizes.empty()) o.sizes = defaultSizes();
  return o;
}

void printUsage() {
  std::printf(
      "usage: banet_bench [--model PATH] [--size WxH]... [--warmup N] [--runs N]\n"
      "                   [--json OUT.json] [--plot OUT.png] [--device SPEC] [--config SPEC]\n"
      "                   [--peak-only]\n"
      "Profiles one BANet-2D forward pass per size: whole-network wall time of compute()\n"
      "(upload, every launch, one wait, read-back; median/min/max over --runs), every kernel\n"
      "launch from profiling events, or the host clock where the driver's timestamps are\n"
      "implausible (the output says which; n/a: no usable time), with its variant, precision,\n"
      "storage and local size (time, MACs, estimated bytes, GFLOP/s, GB/s, %% of the\n"
      "peaks this run measures with its own FMA and copy/triad kernels), the six stages,\n"
      "start-up (program builds with empty caches; in second processes, on PoCL's warm disk\n"
      "cache and on BANet-CL's own kernel cache alone; model load) and device memory. Table on "
      "stdout; --json writes everything;\n"
      "--plot draws the stage and kernel breakdown (PNG, needs OpenCV at build time).\n"
      "Defaults: --model tests/data/banet2d_fixture_weights.safetensors, sizes 512x512,\n"
      "960x544 and 1248x384, --warmup 1 --runs 3. --device: a Runtime device spec (as\n"
      "BANET_DEVICE). --config: the kernel configuration, overrides of the device's auto choice\n"
      "(as BANET_CONFIG: gpu, cpu, cb=4|8|16, storage=buffer|image,\n"
      "precision=fp32|fp16-storage|fp16|fp16-emulated, muladd=fma|mad|auto, tiles=cpu|gpu|auto,\n"
      "comma-separated). --peak-only: print the measured peaks and stop. POCL_CACHE_DIR is set\n"
      "to a fresh temporary directory (PoCL only).\n");
}

}  // namespace banet::bench
