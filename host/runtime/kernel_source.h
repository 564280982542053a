// Program sources by kernel family: common.clh + <family>.cl, with a content hash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace banet::runtime {

struct KernelSource {
  std::string family;  // "conv2d" for cl_kernels/conv2d.cl
  std::string text;    // the full program text handed to clCreateProgramWithSource
  std::uint64_t hash;  // FNV-1a 64 of text: the key of program caches
};

// Every family embedded in the library (the .cl files; .clh files are headers).
std::vector<std::string> kernelFamilies();

// The program for one family. With a non-empty override_dir (a development aid: edit a
// kernel without rebuilding), the files are read from that directory instead of the
// embedded copies. Throws InvalidArgument for an unknown family or unreadable file.
KernelSource loadKernelSource(const std::string& family, const std::string& override_dir = {});

std::uint64_t fnv1a64(const std::string& text);
std::uint64_t fnv1a64(const void* data, std::size_t size);  // the same over raw bytes

}  // namespace banet::runtime
