#include "host/runtime/kernel_source.h"

#include <fstream>
#include <sstream>

#include "host/runtime/cl_error.h"
#include "host/runtime/embedded_kernels.h"

namespace banet::runtime {
namespace {

constexpr const char* kCommonHeader = "common.clh";

std::string embeddedText(const std::string& file) {
  for (const auto& f : embeddedKernelFiles())
    if (f.name == file) return std::string(f.text);
  throw InvalidArgument("no kernel file '" + file + "' is embedded in the library");
}

std::string fileText(const std::string& dir, const std::string& file) {
  std::ifstream in(dir + "/" + file, std::ios::binary);
  if (!in)
    throw KernelSourceError("cannot read kernel override " + dir + "/" + file +
                            " (BANET_KERNEL_DIR / RuntimeOptions::kernel_dir names the folder "
                            "of the cl_kernels sources; unset it to use the built-in ones)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t fnv1a64(const std::string& text) {
  return fnv1a64(text.data(), text.size());
}

std::vector<std::string> kernelFamilies() {
  std::vector<std::string> out;
  for (const auto& f : embeddedKernelFiles()) {
    const std::string name(f.name);
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".cl") == 0)
      out.push_back(name.substr(0, name.size() - 3));
  }
  return out;
}

KernelSource loadKernelSource(const std::string& family, const std::string& override_dir) {
  const std::string file = family + ".cl";
  auto read = [&](const std::string& f) {
    return override_dir.empty() ? embeddedText(f) : fileText(override_dir, f);
  };
  // #line keeps compiler messages pointing at the right file and line.
  std::string text = std::string("#line 1 \"") + kCommonHeader + "\"\n" + read(kCommonHeader) +
                     "\n#line 1 \"" + file + "\"\n" + read(file);
  KernelSource src{family, std::move(text), 0};
  src.hash = fnv1a64(src.text);
  return src;
}

}  // namespace banet::runtime
