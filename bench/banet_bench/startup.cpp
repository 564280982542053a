#include "bench/banet_bench/startup.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

namespace banet::bench {

namespace {

std::string selfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable: " + ec.message());
  return p.string();
}

}  // namespace

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string freshTempDir(const std::string& what) {
  std::string tmpl =
      (std::filesystem::temp_directory_path() / ("banet-bench-" + what + "-XXXXXX")).string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  return tmpl;
}

std::string useFreshPoclCache() {
  const std::string dir = freshTempDir("pocl");
  setenv("POCL_CACHE_DIR", dir.c_str(), 1);
  return dir;
}

void removeTempDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);  // best effort: a leftover temp dir is harmless
}

std::string phaseJson(const StartupPhase& p) {
  const nlohmann::json j = {{"runtime_ms", p.runtime_ms},
                            {"load_ms", p.load_ms},
                            {"first_compute_ms", p.first_compute_ms},
                            {"program_builds", p.program_builds},
                            {"programs_loaded", p.programs_loaded}};
  return j.dump();
}

StartupPhase phaseFromJson(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  StartupPhase p;
  p.runtime_ms = j.at("runtime_ms").get<double>();
  p.load_ms = j.at("load_ms").get<double>();
  p.first_compute_ms = j.at("first_compute_ms").get<double>();
  p.program_builds = j.at("program_builds").get<std::size_t>();
  p.programs_loaded = j.at("programs_loaded").get<std::size_t>();
  return p;
}

ProbedPhase runStartupProbe(const BenchOptions& o, std::pair<int, int> size,
                            const std::string& extra_args) {
  std::string cmd = shellQuote(selfExecutable()) + " --startup-probe --model " +
                    shellQuote(o.model) + " --size " + std::to_string(size.first) + "x" +
                    std::to_string(size.second);
  if (!o.device.empty()) cmd += " --device " + shellQuote(o.device);
  if (!o.config.empty()) cmd += " --config " + shellQuote(o.config);
  cmd += std::string(" --fusion ") + model::expandFusionName(o.fusion);
  if (!extra_args.empty()) cmd += " " + extra_args;
  ProbedPhase probe;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    probe.error = "popen failed";
    return probe;
  }
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  if (status != 0) {
    probe.error = "the probe process failed (status " + std::to_string(status) + "): " + out;
    return probe;
  }
  try {
    probe.phase = phaseFromJson(out);
    probe.measured = true;
  } catch (const std::exception& e) {
    probe.error = std::string("cannot parse the probe's output: ") + e.what();
  }
  return probe;
}

}  // namespace banet::bench
