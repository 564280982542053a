// Which model banet_stereo loads when --model is not given.
#pragma once

#include <string>
#include <vector>

namespace banet::stereo {

struct ModelChoice {
  std::string path;
  bool untrained_fixture = false;  // the test fixture weights: disparity not meaningful
};

// The shipped model (banet2d.safetensors) next to the install prefix of `executable`
// (<prefix>/share/banet/models/) or in the source tree's models/; failing both, the
// fixture weights (<prefix>/share/banet/fixture/, the source tree's tests/data/).
// Throws ToolError(kExitModel) listing the places it looked.
ModelChoice defaultModel(const std::string& executable);

// The warning a tool prints when `choice` is the untrained fixture: "TOOL: warning: ...".
std::string untrainedFixtureWarning(const std::string& tool, const ModelChoice& choice);

// The running program's path (/proc/self/exe), else argv[0].
std::string executablePath(const char* argv0);

}  // namespace banet::stereo
