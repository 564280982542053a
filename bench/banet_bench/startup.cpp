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

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string selfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable: " + ec.message());
  return p.string();
}

}  // namespace

std::string useFreshPoclCache() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "banet-bench-pocl-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  setenv("POCL_CACHE_DIR", tmpl.c_str(), 1);
  return tmpl;
}

void removePoclCache(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);  // best effort: a leftover temp dir is harmless
}

std::string phaseJson(const StartupPhase& p) {
  const nlohmann::json j = {{"runtime_ms", p.runtime_ms},
                            {"load_ms", p.load_ms},
                            {"first_compute_ms", p.first_compute_ms},
                            {"program_builds", p.program_builds}};
  return j.dump();
}

StartupPhase phaseFromJson(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  StartupPhase p;
  p.runtime_ms = j.at("runtime_ms").get<double>();
  p.load_ms = j.at("load_ms").get<double>();
  p.first_compute_ms = j.at("first_compute_ms").get<double>();
  p.program_builds = j.at("program_builds").get<std::size_t>();
  return p;
}

bool runWarmProbe(const BenchOptions& o, std::pair<int, int> size, StartupPhase& warm,
                  std::string& error) {
  std::string cmd = shellQuote(selfExecutable()) + " --startup-probe --model " +
                    shellQuote(o.model) + " --size " + std::to_string(size.first) + "x" +
                    std::to_string(size.second);
  if (!o.device.empty()) cmd += " --device " + shellQuote(o.device);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    error = "popen failed";
    return false;
  }
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  if (status != 0) {
    error = "the probe process failed (status " + std::to_string(status) + "): " + out;
    return false;
  }
  try {
    warm = phaseFromJson(out);
  } catch (const std::exception& e) {
    error = std::string("cannot parse the probe's output: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace banet::bench
