// A temporary directory name private to this test process, and a guard that removes it.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace banet::test {

// <system temp>/<prefix>-<pid>: the same test runs at once under several CTest labels
// (the default device and rusticl), so a fixed name would let one run delete the other's
// files mid-test.
inline std::filesystem::path processTempDir(const std::string& prefix) {
  return std::filesystem::temp_directory_path() /
         (prefix + "-" + std::to_string(static_cast<long>(::getpid())));
}

// Removes `path` (and whatever a test wrote under it) at the end of the scope, so a test
// run leaves nothing in the system temp dir.
class RemoveOnExit {
 public:
  explicit RemoveOnExit(std::filesystem::path path) : path_(std::move(path)) {}
  RemoveOnExit(const RemoveOnExit&) = delete;
  RemoveOnExit& operator=(const RemoveOnExit&) = delete;
  ~RemoveOnExit() {
    std::error_code ec;  // best effort: a failure to clean up must not fail the test
    std::filesystem::remove_all(path_, ec);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace banet::test
