// Scratch files for fuzz targets whose reader takes a path, not bytes: each input is
// written to a per-process file (in /dev/shm when there is one, so no disk I/O) first.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace banet::fuzz {

// A fresh name in memory-backed storage for this process: the pid keeps parallel fuzzers
// (-jobs, -fork) off each other's files.
inline std::filesystem::path scratchPath(const std::string& name) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm", ec)
                                        ? std::filesystem::path("/dev/shm")
                                        : std::filesystem::temp_directory_path();
  return dir / ("banet-fuzz-" + name + "-" + std::to_string(::getpid()));
}

inline void writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// One file, rewritten per input and removed at exit.
class InputFile {
 public:
  // `suffix` is the extension readers that dispatch on it expect (e.g. ".pfm").
  InputFile(const std::string& target, const std::string& suffix)
      : path_(scratchPath(target).string() + suffix) {}
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Replaces the file's contents with `data`; returns its path.
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    writeFile(path_, data, size);
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace banet::fuzz
