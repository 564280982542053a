// The device's FMA throughput and memory bandwidth, measured with cl_kernels/peak.cl on a
// Runtime with profiling on (the event times of the best of a few launches).
#pragma once

#include "bench/banet_bench/results.h"
#include "host/runtime/runtime.h"

namespace banet::bench {

PeakResult measurePeak(runtime::Runtime& rt);
// Each peak the higher of the two.
PeakResult betterOf(const PeakResult& a, const PeakResult& b);

}  // namespace banet::bench
