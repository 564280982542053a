// The table banet_eval prints on stdout: BANet (the model file's network) and StereoSGBM side by
// side.
#pragma once

#include <string>

#include "eval/evaluation.h"

namespace banet::eval {

// Rows: each pair (with `per_pair`), then "all" (pixel-weighted over every known pixel)
// and "mean" (the mean of the per-pair values); a note under the table says which is which.
std::string formatTable(const EvalRun& run, bool per_pair);

}  // namespace banet::eval
