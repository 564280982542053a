#include "stereo/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <system_error>

#include "stereo/exit_codes.h"

namespace banet::stereo {
namespace fs = std::filesystem;

void writeAtomically(const std::string& path,
                     const std::function<void(const std::string&)>& write) {
  fs::path target(path);
  std::error_code ec;
  if (fs::is_symlink(target, ec)) {
    const fs::path resolved = fs::canonical(target, ec);
    if (!ec) target = resolved;
  }
  const fs::file_status status = fs::status(target, ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    write(path);  // a device or a FIFO: renaming over it would replace it
    return;
  }
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), ".partial-%d-%08x", static_cast<int>(getpid()),
                static_cast<unsigned>(std::random_device{}()));
  const fs::path temp =
      target.parent_path() / ("." + target.stem().string() + suffix + target.extension().string());
  try {
    write(temp.string());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
  fs::rename(temp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw ToolError(kExitInput, path + ": cannot replace it with the new file: " + ec.message());
  }
}

}  // namespace banet::stereo
