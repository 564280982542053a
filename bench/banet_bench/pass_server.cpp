#include "bench/banet_bench/pass_server.h"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "bench/banet_bench/measure.h"

namespace banet::bench {

namespace {

std::string sizeName(std::pair<int, int> size) {
  return std::to_string(size.first) + "x" + std::to_string(size.second);
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

}  // namespace

int servePasses(const BenchOptions& options, std::istream& in, std::FILE* out) {
  Session s = startSession(options, options.sizes.front());
  std::map<std::string, StereoPair> pairs;
  std::vector<float> disparity;
  for (const auto& size : options.sizes) {
    const StereoPair& pair =
        pairs.try_emplace(sizeName(size), size.first, size.second).first->second;
    for (int i = 0; i < std::max(1, options.warmup); ++i) timedPass(s, pair, disparity);
  }
  s.rt->takeLaunchRecords();  // profiling stays on, as in --runs; the records are not kept
  std::fprintf(out, "ready\n");
  std::fflush(out);
  for (std::string line; std::getline(in, line);) {
    const std::string request = trimmed(line);
    if (request.empty()) continue;
    const auto pair = pairs.find(request);
    if (pair == pairs.end()) {
      std::fprintf(out, "error '%s' is not a size of this run's --size\n", request.c_str());
    } else {
      std::fprintf(out, "%s %.3f\n", request.c_str(), timedPass(s, pair->second, disparity));
      s.rt->takeLaunchRecords();
    }
    std::fflush(out);
  }
  return 0;
}

}  // namespace banet::bench
