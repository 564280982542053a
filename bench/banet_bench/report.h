// banet_bench's outputs: the human table and the JSON document.
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>

#include "bench/banet_bench/results.h"

namespace banet::bench {

// Top-level keys: device, config, model, warmup, runs, sizes (names in order), peak,
// startup, memory, network, macs, stages, kernels; the last five map a size name
// ("512x512") to its values.
nlohmann::json toJson(const BenchResult& result);

// `top` slowest launches per size.
void printTable(std::FILE* out, const BenchResult& result, std::size_t top = 15);

}  // namespace banet::bench
