// --pass-per-line: one timed forward pass per request line on stdin, for a peer bench that
// interleaves its peers pass by pass (bench/peers/run_peers.py). On a shared machine the
// speed drifts over seconds; passes taken in turn see the same drift, blocks of passes do not.
#pragma once

#include <cstdio>
#include <istream>

#include "bench/banet_bench/options.h"

namespace banet::bench {

// Starts a session, warms up every size of `options` (at least one pass each: the first pass
// at a size allocates its tensors), prints "ready", then answers each line of `in`:
//   "WxH" (one of --size)  ->  "WxH MS" (the wall time of one compute(), as --runs times it)
//   anything else          ->  "error MESSAGE" (and goes on)
// until end of input. Returns the exit code.
int servePasses(const BenchOptions& options, std::istream& in, std::FILE* out);

}  // namespace banet::bench
