#include "host/runtime/binary_cache.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "banet/version.h"
#include "host/runtime/kernel_source.h"

namespace banet::runtime {
namespace {

namespace fs = std::filesystem;

// File layout: magic, key length and text, binary length and bytes, FNV-1a 64 of the
// binary (catches truncation and bit rot that a driver might otherwise accept).
constexpr char kMagic[8] = {'B', 'A', 'N', 'E', 'T', 'C', 'L', '1'};

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::uint64_t checksum(const std::vector<unsigned char>& bytes) {
  return fnv1a64(bytes.data(), bytes.size());
}

template <typename T>
void put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(value));
}

template <typename T>
bool get(std::istream& in, T& value) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof(value)));
}

// Bytes from the read position to the end of the file (0 when it cannot tell).
std::uint64_t bytesLeft(std::istream& in) {
  const std::streamoff here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(here);
  return here < 0 || end < here ? 0 : static_cast<std::uint64_t>(end - here);
}

}  // namespace

std::string binaryCacheKey(const DeviceInfo& device, const std::string& family,
                           std::uint64_t source_hash, const std::string& build_options) {
  std::ostringstream key;
  key << "banet " << BANET_VERSION_MAJOR << '.' << BANET_VERSION_MINOR << '.' << BANET_VERSION_PATCH
      << "\nplatform " << device.platform_name << " | " << device.platform_version << "\ndevice "
      << device.name << " | " << device.vendor << " | " << device.device_version << "\ndriver "
      << device.driver_version << "\nfamily " << family << " source " << hex64(source_hash)
      << "\noptions " << build_options;
  return key.str();
}

BinaryCache::BinaryCache(std::string dir) : dir_(std::move(dir)) {}

std::string BinaryCache::pathFor(const std::string& key) const {
  return (fs::path(dir_) / (hex64(fnv1a64(key)) + ".clbin")).string();
}

std::optional<std::vector<unsigned char>> BinaryCache::load(const std::string& key,
                                                            std::string& problem) const {
  if (!enabled()) return std::nullopt;
  const std::string path = pathFor(key);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;  // a plain miss
  const auto reject = [&](const std::string& why) {
    problem = "cache file " + path + " rejected: " + why;
    return std::nullopt;
  };
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    return reject("not a BANet-CL program binary");
  std::uint32_t key_size = 0;
  // Length fields are checked against the file before anything of their size is
  // allocated: a corrupt one must not cost megabytes (or, for the binary, 2 GiB).
  if (!get(in, key_size) || key_size > (1u << 20) || key_size > bytesLeft(in))
    return reject("truncated key");
  std::string stored_key(key_size, '\0');
  if (!in.read(stored_key.data(), key_size)) return reject("truncated key");
  if (stored_key != key) return reject("made for another program, device or driver");
  std::uint64_t size = 0;
  if (!get(in, size) || size == 0 || size > (std::uint64_t{1} << 31))
    return reject("bad binary size");
  if (size + sizeof(std::uint64_t) > bytesLeft(in)) return reject("truncated binary");
  std::vector<unsigned char> binary(static_cast<std::size_t>(size));
  std::uint64_t stored_checksum = 0;
  if (!in.read(reinterpret_cast<char*>(binary.data()), static_cast<std::streamsize>(size)) ||
      !get(in, stored_checksum))
    return reject("truncated binary");
  if (stored_checksum != checksum(binary)) return reject("checksum mismatch");
  return binary;
}

bool BinaryCache::store(const std::string& key, const std::vector<unsigned char>& binary,
                        std::string& problem) const {
  if (!enabled()) return false;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_, ec)) {
    problem = "cache directory " + dir_ + " cannot be created" +
              (ec ? ": " + ec.message() : std::string(" (a file is in the way)"));
    return false;
  }
  const std::string path = pathFor(key);
  // A name no other writer picks: two processes filling one cache race only on rename,
  // which replaces whole files.
  const std::string tmp = path + ".tmp" + hex64(std::random_device{}());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof(kMagic));
    put(out, static_cast<std::uint32_t>(key.size()));
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    put(out, static_cast<std::uint64_t>(binary.size()));
    out.write(reinterpret_cast<const char*>(binary.data()),
              static_cast<std::streamsize>(binary.size()));
    put(out, checksum(binary));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      problem = "cannot write cache file " + tmp;
      return false;
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    problem = "cannot rename cache file into " + path + ": " + ec.message();
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace banet::runtime
