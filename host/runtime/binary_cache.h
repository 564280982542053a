// On-disk cache of compiled OpenCL program binaries (banet_options.cache_dir).
//
// Compiling every kernel family at start-up costs seconds on mobile drivers. A cached
// binary is keyed by everything that can change what the compiler makes of a program:
// library version, platform, device, driver, the source's hash and the build options.
// The key's text is stored in the file and compared on load, so a hash collision or a
// stale file is rejected (and reported) instead of loaded.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/runtime/device.h"

namespace banet::runtime {

// The identity of one compiled program on one device.
std::string binaryCacheKey(const DeviceInfo& device, const std::string& family,
                           std::uint64_t source_hash, const std::string& build_options);

class BinaryCache {
 public:
  // An empty dir disables the cache (every lookup misses, stores do nothing). The
  // directory is created on the first store when missing.
  explicit BinaryCache(std::string dir);

  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }
  // The file a key lives in (inside dir).
  std::string pathFor(const std::string& key) const;

  // The binary stored for key; nullopt when there is none. A file that exists but is
  // truncated, corrupt or made for another key yields nullopt and sets problem to why.
  std::optional<std::vector<unsigned char>> load(const std::string& key,
                                                 std::string& problem) const;
  // Writes atomically (temporary file, then rename), so a crash or a second process
  // never leaves a half-written file under the final name. Returns false with a problem
  // when the directory or file cannot be written; never throws for I/O.
  bool store(const std::string& key, const std::vector<unsigned char>& binary,
             std::string& problem) const;

 private:
  std::string dir_;
};

}  // namespace banet::runtime
