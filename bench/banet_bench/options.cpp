#include "bench/banet_bench/options.h"

#include <cstdio>
#include <stdexcept>

#include "cli/command_line.h"
#include "host/runtime/cl_error.h"
#include "host/runtime/kernel_config.h"

namespace banet::bench {

std::vector<std::pair<int, int>> defaultSizes() {
  return {{512, 512}, {960, 544}, {1248, 384}};
}

namespace {

constexpr const char* kDescription =
    "usage: banet_bench [--model PATH] [--size WxH]... [--warmup N] [--runs N]\n"
    "                   [--json OUT.json] [--plot OUT.png] [--device SPEC] [--config SPEC]\n"
    "                   [--fusion none|auto|strided|all] [--no-project-fusion]\n"
    "                   [--no-startup] [--peak-only] [--pass-per-line]\n"
    "                   [--stream N [--in-flight K]]\n\n"
    "Profiles one forward pass per size of the model file's network (BANet-2D or\n"
    "BANet-3D): whole-network wall time of compute()\n"
    "(upload, every launch, one wait, read-back; median/min/max over --runs), every kernel\n"
    "launch from profiling events, or the host clock where the driver's timestamps are\n"
    "implausible (the output says which; n/a: no usable time), with its variant, precision,\n"
    "storage and local size (time, MACs, estimated bytes, GFLOP/s, GB/s, % of the peaks\n"
    "this run measures with its own FMA and copy/triad kernels), the six stages, start-up\n"
    "(program builds with empty caches; in second processes, on PoCL's warm disk cache and\n"
    "on BANet-CL's own kernel cache alone; model load) and device memory. Table on stdout.\n"
    "--stream N instead measures frames/s through the C API over N frames per size:\n"
    "banet_compute one after the other, then banet_submit/banet_wait with K frames in\n"
    "flight, every asynchronous result checked bit for bit against the synchronous one.";
constexpr const char* kFooter =
    "POCL_CACHE_DIR is set to a fresh temporary directory (PoCL only), except with\n"
    "--no-startup, --pass-per-line, --stream and --peak-only.\n"
    "exit codes: 0 ok, 2 usage, 1 failure";

// An integer >= `minimum` into `field`.
cli::OptionSetter atLeast(int minimum, int* field) {
  return [minimum, field](const std::string& v) {
    std::size_t used = 0;
    try {
      *field = std::stoi(v, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.size() || *field < minimum)
      return "needs an integer >= " + std::to_string(minimum);
    return std::string();
  };
}

std::string storeSize(const std::string& v, std::vector<std::pair<int, int>>* sizes) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(v.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0)
    return "needs WxH with positive W and H";
  sizes->emplace_back(w, h);
  return "";
}

std::string storeConfig(const std::string& v, std::string* config) {
  try {
    (void)parseConfigSpec(v, {});  // the syntax, before any temporary directory exists
  } catch (const Error& e) {
    // Thrown as it is: the runtime's message names the spec and what is wrong with it.
    throw CLI::ValidationError(std::string("--config: ") + e.what());
  }
  if (v.empty()) return "needs a spec, e.g. gpu or cb=8";
  *config = v;
  return "";
}

// Every option of banet_bench, stored into `o`, with its help.
void defineOptions(CLI::App& app, BenchOptions& o) {
  cli::configure(app, kDescription, kFooter);
  app.option_defaults()->group("options");
  cli::addPath(app, "--model", &o.model,
               "the weights (default\n"
               "tests/data/banet2d_fixture_weights.safetensors)");
  cli::addValue(
      app, "--size", "WxH", [&o](const std::string& v) { return storeSize(v, &o.sizes); },
      "a size to profile, repeatable (default 512x512, 960x544 and\n1248x384)");
  cli::addValue(app, "--warmup", "N", atLeast(0, &o.warmup), "untimed passes per size (default 1)");
  cli::addValue(app, "--runs", "N", atLeast(1, &o.runs),
                "timed passes per size (default 3): median, min, max");
  cli::addPath(app, "--json", &o.json_path, "writes everything as JSON", "OUT.json");
  cli::addPath(app, "--plot", &o.plot_path,
               "draws the stage and kernel breakdown (PNG, needs OpenCV at\nbuild time)",
               "OUT.png");
  auto device = [&o](const std::string& v) {
    o.device = v;
    return std::string();
  };
  cli::addValue(app, "--device", "SPEC", device,
                "a Runtime device spec, as BANET_DEVICE (default: BANET_DEVICE,\nthen auto)");
  cli::addValue(
      app, "--config", "SPEC", [&o](const std::string& v) { return storeConfig(v, &o.config); },
      "the kernel configuration, overrides of the device's auto choice\n"
      "(for BANet-3D a buffer block of at most 8, its volumes' width)\n"
      "(as BANET_CONFIG: gpu, cpu, cb=4|8|16, storage=buffer|image,\n"
      "precision=fp32|fp16-storage|fp16|fp16-emulated,\n"
      "muladd=fma|mad|auto, tiles=cpu|gpu|auto,\n"
      "conv3x3=direct|winograd|auto, comma-separated)");
  auto fusion = [&o](const std::string& v) {
    return model::expandFusionFromName(v, &o.fusion)
               ? std::string()
               : std::string("needs none, auto, strided or all");
  };
  cli::addValue(app, "--fusion", "none|auto|strided|all", fusion,
                "which inverted-residual expansions run fused into their\n"
                "depthwise conv (default auto: where measured faster;\ndocs/fusion.md)");
  app.add_flag("--no-project-fusion", o.no_project_fusion,
               "run each depthwise conv and its 1x1 projection as two launches\n"
               "(default: one, the depthwise output never stored; docs/fusion.md)");
  app.add_flag("--no-startup", o.no_startup,
               "skip the cold start-up: keep POCL_CACHE_DIR as it is, no probe\n"
               "processes (start-up in the JSON is null)");
  app.add_flag("--peak-only", o.peak_only, "print the measured peaks and stop");
  app.add_flag("--pass-per-line", o.pass_per_line,
               "no profile: warm up each --size, print 'ready', then per stdin\n"
               "line WxH (a --size) one pass, answered 'WxH MS' (its wall ms);\n"
               "for peer benches that take their peers' passes in turn\n"
               "(bench/peers/run_peers.py). Keeps POCL_CACHE_DIR as it is");
  cli::addValue(app, "--stream", "N", atLeast(1, &o.stream),
                "frames/s synchronous vs asynchronous over N frames per size\n"
                "(no profile; --json gets the numbers)");
  cli::addValue(app, "--in-flight", "K", atLeast(1, &o.stream_in_flight),
                "frames in flight in the --stream asynchronous run (default 2,\nat most 16)");
  app.add_flag("-h,--help", o.help, "this help");

  // Internal: the start-up probe's second process (startup.cpp), not in the help.
  app.option_defaults()->group("");
  app.add_flag("--startup-probe", o.startup_probe);
  app.add_flag("--fresh-pocl-cache", o.fresh_pocl_cache);
  cli::addPath(app, "--kernel-cache", &o.kernel_cache_dir, "");
}

}  // namespace

BenchOptions parseOptions(int argc, char** argv) {
  BenchOptions o;
  CLI::App app;
  defineOptions(app, o);
  if (const std::string error = cli::parse(app, argc, argv); !error.empty())
    throw std::invalid_argument(error);
  if (o.sizes.empty()) o.sizes = defaultSizes();
  return o;
}

void printUsage() {
  BenchOptions unused;
  CLI::App app;
  defineOptions(app, unused);
  std::fputs(app.help().c_str(), stdout);
}

}  // namespace banet::bench
