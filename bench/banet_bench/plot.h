// --plot: one PNG with a stacked bar of the six stages per size and the slowest launches
// of each size as bars. Drawn with OpenCV, which only the bench links (never libbanet).
#pragma once

#include <string>

#include "bench/banet_bench/results.h"

namespace banet::bench {

bool plotAvailable();  // false when the build found no OpenCV
void writePlot(const BenchResult& result, const std::string& path);  // throws on failure

}  // namespace banet::bench
