// A temporary directory name private to this test process.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace banet::test {

// <system temp>/<prefix>-<pid>: the same test runs at once under several CTest labels
// (the default device and rusticl), so a fixed name would let one run delete the other's
// files mid-test.
inline std::filesystem::path processTempDir(const std::string& prefix) {
  return std::filesystem::temp_directory_path() /
         (prefix + "-" + std::to_string(static_cast<long>(::getpid())));
}

}  // namespace banet::test
