// Fuzz target: the kernel-cache file reader (BinaryCache::load, host/runtime/
// binary_cache.h) on arbitrary file contents. load() must answer a binary or nullopt with
// a reason and never throw; the file is written where load() looks for its key.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

#include "host/runtime/binary_cache.h"
#include "tests/fuzz/fuzz_input_file.h"

namespace {

using banet::runtime::BinaryCache;

// A key of the real format, from a made-up device: no OpenCL call is involved.
std::string deviceKey() {
  banet::runtime::DeviceInfo device;
  device.platform_name = "Fuzz Platform";
  device.platform_version = "OpenCL 3.0 fuzz";
  device.name = "fuzz-device";
  device.vendor = "nobody";
  device.device_version = "OpenCL 3.0";
  device.driver_version = "0.0";
  return banet::runtime::binaryCacheKey(device, "elementwise", 0x0123456789abcdefull,
                                        "-cl-std=CL1.2");
}

// The key the file says it was made for (magic, u32 length, text): loading under it too
// lets inputs with an intact key field reach the size and checksum checks, whatever the
// library version in the key text.
std::string keyInFile(const std::uint8_t* data, std::size_t size) {
  std::uint32_t length = 0;
  if (size < 12) return {};
  std::memcpy(&length, data + 8, sizeof(length));
  if (length > size - 12) return {};
  return std::string(reinterpret_cast<const char*>(data) + 12, length);
}

class CacheDir {
 public:
  CacheDir() : dir_(banet::fuzz::scratchPath("cache").string()) {
    std::filesystem::create_directories(dir_);
  }
  ~CacheDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::string& path() const { return dir_; }

 private:
  std::string dir_;
};

void loadAs(const BinaryCache& cache, const std::string& key, const std::uint8_t* data,
            std::size_t size) {
  const std::string path = cache.pathFor(key);
  banet::fuzz::writeFile(path, data, size);
  std::string problem;
  const auto binary = cache.load(key, problem);
  // A file that is there is loaded (never empty) or rejected with a reason.
  if (binary ? binary->empty() : problem.empty()) {
    std::fprintf(stderr, "fuzz_binary_cache: load() answered %s\n",
                 binary ? "an empty binary" : "no reason");
    std::abort();
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);  // each key has its own file name
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const CacheDir dir;
  static const BinaryCache cache(dir.path());
  static const std::string device_key = deviceKey();
  loadAs(cache, device_key, data, size);
  const std::string own_key = keyInFile(data, size);
  if (!own_key.empty() && own_key != device_key) loadAs(cache, own_key, data, size);
  return 0;
}
