// The --json report of banet_eval: options, model, device, SGBM parameters, every pair and
// the totals (docs/eval.md, "JSON"). Undefined metrics (no known pixel) are null.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "eval/evaluation.h"

namespace banet::eval {

nlohmann::json reportJson(const EvalRun& run, const EvalOptions& options);

// Writes `report` indented, creating parent folders; throws ToolError(kExitInput).
void writeJson(const std::string& path, const nlohmann::json& report);

}  // namespace banet::eval
