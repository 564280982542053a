// Start-up with an empty and a warm program cache. PoCL-specific: PoCL keeps compiled
// programs on disk in POCL_CACHE_DIR; the bench points it at a fresh temporary directory
// before the first OpenCL call (the cold start is this process) and then runs itself once
// more on the filled directory (the warm start: a second process, so nothing comes from
// the in-process program cache of a Runtime). Other drivers ignore the variable, and then
// "warm" only means whatever cache that driver keeps.
#pragma once

#include <string>

#include "bench/banet_bench/options.h"
#include "bench/banet_bench/results.h"

namespace banet::bench {

// Creates a fresh directory and sets POCL_CACHE_DIR to it; returns its path.
std::string useFreshPoclCache();
void removePoclCache(const std::string& dir);

// Runs this executable with --startup-probe at `size` and parses the phase it prints.
// Returns false (with `error` set) when the child fails.
bool runWarmProbe(const BenchOptions& options, std::pair<int, int> size, StartupPhase& warm,
                  std::string& error);

// The probe's one line of output, and its parser.
std::string phaseJson(const StartupPhase& phase);
StartupPhase phaseFromJson(const std::string& text);

}  // namespace banet::bench
