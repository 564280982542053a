#include "stereo/pfm.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "stereo/atomic_file.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"

namespace banet::stereo {
namespace {

bool hostIsLittleEndian() {
  const std::uint32_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

std::uint32_t byteSwap(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

}  // namespace

void writePfm(const std::string& path, const cv::Mat& plane) {
  CV_Assert(plane.type() == CV_32FC1);
  createParentFolders(path);
  writeAtomically(path, [&](const std::string& file) {
    std::ofstream out(file, std::ios::binary);
    if (!out) throw ToolError(kExitInput, path + ": cannot open for writing");
    // The scale's sign gives the byte order; the values are written in the host's order.
    out << "Pf\n"
        << plane.cols << ' ' << plane.rows << '\n'
        << (hostIsLittleEndian() ? "-1.0" : "1.0") << '\n';
    for (int y = plane.rows - 1; y >= 0; --y)
      out.write(reinterpret_cast<const char*>(plane.ptr<float>(y)),
                static_cast<std::streamsize>(plane.cols * sizeof(float)));
    out.close();
    if (!out) throw ToolError(kExitInput, path + ": write failed (disk full?)");
  });
}

cv::Mat readPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ToolError(kExitInput, path + ": cannot open");
  std::string magic;
  long long width = 0, height = 0;
  double scale = 0;
  in >> magic >> width >> height >> scale;
  if (!in || magic != "Pf" || width <= 0 || height <= 0 || width > (1 << 16) ||
      height > (1 << 16) || scale == 0)
    throw ToolError(kExitInput, path + ": not a one-channel PFM (\"Pf\", size, scale)");
  in.get();  // the single whitespace character that ends the header
  cv::Mat plane(static_cast<int>(height), static_cast<int>(width), CV_32FC1);
  const bool swap = (scale < 0) != hostIsLittleEndian();
  for (int y = plane.rows - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(plane.ptr<float>(y)),
            static_cast<std::streamsize>(plane.cols * sizeof(float)));
    if (!in) throw ToolError(kExitInput, path + ": truncated PFM data");
    if (swap) {
      auto* words = plane.ptr<std::uint32_t>(y);
      for (int x = 0; x < plane.cols; ++x) words[x] = byteSwap(words[x]);
    }
  }
  return plane;
}

}  // namespace banet::stereo
