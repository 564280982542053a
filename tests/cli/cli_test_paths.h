// A scratch folder of this test process inside the build tree (BANET_CLI_SCRATCH_DIR), with
// its pid in the name so that parallel runs never share files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace banet::stereo {

inline std::string tempPath(const std::string& name) {
  const auto dir = std::filesystem::path(BANET_CLI_SCRATCH_DIR) / std::to_string(::getpid());
  const auto path = dir / name;
  std::filesystem::create_directories(path.parent_path());
  return path.string();
}

}  // namespace banet::stereo
