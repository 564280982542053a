// Start-up with empty and warm program caches. PoCL keeps compiled programs on disk in
// POCL_CACHE_DIR; the bench points it at a fresh temporary directory before the first
// OpenCL call and gives the Runtime a fresh kernel cache (cache_dir): the cold start is
// this process, filling both. Then it runs itself twice more (second processes, so nothing
// comes from a Runtime's in-process cache): on the filled PoCL cache without a kernel
// cache, and on an empty PoCL cache with the filled kernel cache (what BANet-CL's cache
// alone saves). Other drivers ignore POCL_CACHE_DIR; "warm" then means their own cache.
#pragma once

#include <string>

#include "bench/banet_bench/options.h"
#include "bench/banet_bench/results.h"

namespace banet::bench {

// A fresh empty directory under the system temp dir ("banet-bench-<what>-XXXXXX").
std::string freshTempDir(const std::string& what);
// Creates a fresh directory and sets POCL_CACHE_DIR to it; returns its path.
std::string useFreshPoclCache();
void removeTempDir(const std::string& dir);

// Runs this executable with --startup-probe (plus `extra_args`) at `size` and parses the
// phase it prints; a child that fails leaves `measured` false and says why in `error`.
ProbedPhase runStartupProbe(const BenchOptions& options, std::pair<int, int> size,
                            const std::string& extra_args);
std::string shellQuote(const std::string& s);

// The probe's one line of output, and its parser.
std::string phaseJson(const StartupPhase& phase);
StartupPhase phaseFromJson(const std::string& text);

}  // namespace banet::bench
