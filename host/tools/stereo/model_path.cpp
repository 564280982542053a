#include "stereo/model_path.h"

#include <filesystem>
#include <system_error>

#include "stereo/exit_codes.h"

#ifndef BANET_SOURCE_DIR
#error "BANET_SOURCE_DIR must name the source tree (set by CMakeLists.txt)"
#endif
#ifndef BANET_DATA_FROM_BIN
#error "BANET_DATA_FROM_BIN must give <datadir>/banet relative to <bindir>"
#endif

namespace banet::stereo {
namespace fs = std::filesystem;

namespace {

constexpr const char* kShippedModel = "banet2d.safetensors";
constexpr const char* kFixtureWeights = "banet2d_fixture_weights.safetensors";

}  // namespace

std::string executablePath(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return self.string();
  return argv0 != nullptr ? std::string(argv0) : std::string();
}

std::string untrainedFixtureWarning(const std::string& tool, const ModelChoice& choice) {
  return tool +
         ": warning: the shipped model (models/banet2d.safetensors) was not found, so this "
         "runs the UNTRAINED fixture weights\n  " +
         choice.path +
         "\n  The disparity they produce is not meaningful: it exercises the pipeline, it "
         "does not measure the scene. Use --model PATH for real weights.\n";
}

ModelChoice defaultModel(const std::string& executable) {
  const fs::path data = fs::path(executable).parent_path() / BANET_DATA_FROM_BIN;
  const fs::path source = BANET_SOURCE_DIR;
  const std::vector<ModelChoice> candidates = {
      {(data / "models" / kShippedModel).lexically_normal().string(), false},
      {(source / "models" / kShippedModel).string(), false},
      {(data / "fixture" / kFixtureWeights).lexically_normal().string(), true},
      {(source / "tests" / "data" / kFixtureWeights).string(), true},
  };
  std::string looked;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c.path, ec)) return c;
    looked += "\n  " + c.path;
  }
  throw ToolError(kExitModel, "no model found (give --model PATH); looked for:" + looked);
}

}  // namespace banet::stereo
