// Checks a banet_bench --json file (and, when given, that the --plot PNG exists): every
// top-level key, every per-size section, and every field of each stage and kernel entry,
// with the right JSON type. Times are numbers, or null where the timing source is "n/a"
// (the driver gave no usable time). Values are not judged (no timing assertions), except
// that the configuration starts with CONFIG_PREFIX when given (--config runs), and that
// start-up is null, not measured, with --no-startup (a run given that option).
// Usage: bench_json_check OUT.json [OUT.png] [--config-prefix PREFIX] [--no-startup]
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
int failures = 0;

void fail(const std::string& what) {
  std::fprintf(stderr, "bench_json_check: %s\n", what.c_str());
  ++failures;
}

// `keys` must be present in `j` (at `where`) and be numbers, except the ones in `strings`.
void require(const json& j, const std::string& where, const std::vector<std::string>& numbers,
             const std::vector<std::string>& strings = {},
             const std::vector<std::string>& arrays = {}) {
  if (!j.is_object()) return fail(where + " is not an object");
  for (const auto& k : numbers)
    if (!j.contains(k) || !j[k].is_number()) fail(where + "." + k + " missing or not a number");
  for (const auto& k : strings)
    if (!j.contains(k) || !j[k].is_string()) fail(where + "." + k + " missing or not a string");
  for (const auto& k : arrays)
    if (!j.contains(k) || !j[k].is_array()) fail(where + "." + k + " missing or not an array");
}

// `keys` must be numbers, or null when `may_be_unknown` (a time, or a rate from one, whose
// timing source is "n/a").
void requireTimes(const json& j, const std::string& where, const std::vector<std::string>& keys,
                  bool may_be_unknown) {
  for (const auto& k : keys) {
    if (!j.contains(k))
      fail(where + "." + k + " missing");
    else if (!j[k].is_number() && !(may_be_unknown && j[k].is_null()))
      fail(where + "." + k +
           (may_be_unknown ? " is neither a number nor null" : " is not a number"));
  }
}

bool isTimingSource(const json& j) {
  return j.is_string() && (j == "device" || j == "host" || j == "n/a" || j == "mixed");
}

void checkPhase(const json& j, const std::string& where) {
  require(j, where,
          {"runtime_ms", "load_ms", "first_compute_ms", "total_ms", "program_builds",
           "programs_loaded"});
}

}  // namespace

int main(int argc, char** argv) {
  std::string plot, config_prefix;
  bool no_startup = false;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--config-prefix" && i + 1 < argc)
      config_prefix = argv[++i];
    else if (std::string(argv[i]) == "--no-startup")
      no_startup = true;
    else
      plot = argv[i];
  }
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: bench_json_check OUT.json [OUT.png] [--config-prefix P] [--no-startup]\n");
    return 2;
  }
  json j;
  try {
    std::ifstream f(argv[1]);
    j = json::parse(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_json_check: cannot parse %s: %s\n", argv[1], e.what());
    return 1;
  }
  require(j, "", {"warmup", "runs"}, {"device", "config", "config_spec", "fusion", "model"},
          {"sizes"});
  if (!isTimingSource(j["timing_source"])) fail("timing_source missing or not a source");
  if (j["config"].is_string() && j["config"].get<std::string>().rfind(config_prefix, 0) != 0)
    fail("config " + j["config"].get<std::string>() + " does not start with " + config_prefix);
  require(j["peak"], "peak",
          {"fma_gflops", "fma_vector_width", "copy_gbps", "triad_gbps", "bandwidth_gbps",
           "stream_bytes"});
  if (no_startup) {
    if (!j.contains("startup") || !j["startup"].is_null()) fail("startup is not null");
  } else {
    require(j["startup"], "startup",
            {"program_build_ms_estimate", "weights_read_ms", "model_load_ms"},
            {"pocl_cache_dir", "warm_error", "kernel_cache_dir", "kernel_cache_error",
             "both_caches_error"});
    checkPhase(j["startup"]["cold"], "startup.cold");
    checkPhase(j["startup"]["warm"], "startup.warm");
    checkPhase(j["startup"]["kernel_cache"], "startup.kernel_cache");
    checkPhase(j["startup"]["both_caches"], "startup.both_caches");
    // The third process must have found every program the first one built in the cache.
    const json& kc = j["startup"]["kernel_cache"];
    if (kc.is_object() && (kc["program_builds"] != 0 ||
                           kc["programs_loaded"] != j["startup"]["cold"]["program_builds"]))
      fail("startup.kernel_cache built programs or did not load all of them");
  }
  for (const char* section : {"network", "macs", "memory", "stages", "kernels"})
    if (!j.contains(section) || !j[section].is_object()) fail(std::string(section) + " missing");
  if (failures) return 1;
  if (j["sizes"].empty()) fail("sizes is empty");
  for (const auto& size_name : j["sizes"]) {
    const std::string n = size_name.get<std::string>();
    require(j["network"][n], "network." + n,
            {"width", "height", "padded_width", "padded_height", "median_ms", "min_ms", "max_ms",
             "launches", "gflops"},
            {}, {"wall_ms"});
    const json& source = j["network"][n]["timing_source"];
    if (!isTimingSource(source)) fail("network." + n + ".timing_source missing or not a source");
    const bool unknown_possible = source != "device" && source != "host";
    requireTimes(j["network"][n], "network." + n, {"kernel_sum_ms"}, unknown_possible);
    if (!j["macs"][n].is_number() || j["macs"][n].get<double>() <= 0)
      fail("macs." + n + " missing or not positive");
    require(j["memory"][n], "memory." + n,
            {"weight_bytes", "tensor_bytes", "allocated_bytes_at_size", "peak_bytes_estimate"});
    const json& stages = j["stages"][n];
    if (!stages.is_array() || stages.size() != 6) fail("stages." + n + " is not 6 stages");
    for (const auto& s : stages) {
      require(s, "stages." + n + "[]", {"macs", "launches"}, {"name"});
      requireTimes(s, "stages." + n + "[]", {"ms", "share"}, unknown_possible);
    }
    const json& kernels = j["kernels"][n];
    if (!kernels.is_array() || kernels.empty()) fail("kernels." + n + " is empty");
    for (const auto& k : kernels) {
      const std::string where = "kernels." + n + "[]";
      require(k, where, {"macs", "bytes"},
              {"kernel", "layer", "layer_kind", "stage", "variant", "config", "precision",
               "storage", "timing_source"},
              {"global", "local"});
      if (!isTimingSource(k["timing_source"]) || k["timing_source"] == "mixed")
        fail(where + ".timing_source is not device, host or n/a");
      requireTimes(
          k, where,
          {"median_ms", "gflops", "gbps", "pct_peak_flops", "pct_peak_bandwidth", "pct_peak"},
          k["timing_source"] == "n/a");
      if (k["precision"] != "fp32" && k["precision"] != "fp16-storage" &&
          k["precision"] != "fp16" && k["precision"] != "fp16-emulated")
        fail(where + ".precision " + k["precision"].dump() + " is not a precision");
      if (k["storage"] != "buffer" && k["storage"] != "image")
        fail(where + ".storage " + k["storage"].dump() + " is not buffer or image");
      if (k["global"].is_array() && k["local"].is_array()) {
        if (k["local"].size() != k["global"].size() || k["local"].empty())
          fail(where + ".local does not have the rank of global");
        for (const auto& l : k["local"])
          if (!l.is_number_unsigned() || l.get<unsigned long>() == 0)
            fail(where + ".local has a size that is not a positive integer");
      }
    }
  }
  if (!plot.empty() && !std::ifstream(plot).good()) fail("no plot at " + plot);
  if (failures) return 1;
  std::printf("bench_json_check: %s has every field (%zu sizes)\n", argv[1], j["sizes"].size());
  return 0;
}
