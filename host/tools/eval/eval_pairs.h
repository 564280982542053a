// The pairs banet_eval scores: the --list lines ("left right gt") or the single
// --left/--right/--gt pair, every file checked to exist before the model loads.
#pragma once

#include <string>
#include <vector>

#include "eval/eval_options.h"

namespace banet::eval {

struct EvalPair {
  std::string left, right, gt;
  int line = 0;  // in the list; 0 for the command-line pair
};

// Throws ToolError(kExitInput) for a bad list (stereo::readListFile) or a missing file,
// with the list's "path:LINE: " in front.
std::vector<EvalPair> pairsToEvaluate(const EvalOptions& options);

// "pairs.txt:3: " for a pair of the list, "" for the command-line pair.
std::string pairLocation(const EvalOptions& options, const EvalPair& pair);

}  // namespace banet::eval
