#include "stereo/pfm.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>

#include <opencv2/imgcodecs.hpp>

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

// The next header field as OpenCV's decoder reads it: the bytes up to one whitespace byte,
// which is consumed. Nothing at the end of the file or past 32 bytes.
std::optional<std::string> headerField(std::istream& in) {
  std::string field;
  for (char c = 0; field.size() <= 32 && in.get(c);) {
    if (std::isspace(static_cast<unsigned char>(c))) return field;
    field += c;
  }
  return std::nullopt;
}

bool isSize(const std::optional<std::string>& field, int* value) {
  if (!field || field->empty() || field->size() > 5) return false;
  for (char c : *field)
    if (c < '0' || c > '9') return false;
  *value = std::atoi(field->c_str());
  return *value > 0 && *value <= (1 << 16);
}

// OpenCV divides the values by |scale| as a float: it must be finite and not 0.
bool isScale(const std::optional<std::string>& field) {
  if (!field || field->empty()) return false;
  char* end = nullptr;
  const float scale = std::strtof(field->c_str(), &end);
  return end == field->c_str() + field->size() && std::isfinite(scale) && scale != 0.f;
}

}  // namespace

// Our own writer: OpenCV 4.6's PFM encoder ignores failed writes (with the disk full,
// imwrite returns true and leaves a truncated file, which writeAtomically would then rename
// over the earlier output), and imencode goes through a file in /tmp the same way.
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

// The header is checked here, in the grammar OpenCV's decoder reads, and the rows must all
// be there: OpenCV reports a bad file only on stderr (and returns an empty image), and it
// would read a colour "PF" file too.
cv::Mat readPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ToolError(kExitInput, path + ": cannot open");
  char magic[3] = {};
  int width = 0, height = 0;
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, "Pf\n", sizeof magic) != 0 ||
      !isSize(headerField(in), &width) || !isSize(headerField(in), &height) ||
      !isScale(headerField(in)))
    throw ToolError(kExitInput, path + ": not a one-channel PFM (\"Pf\", size, scale)");
  const std::streamoff rows_at = in.tellg();
  in.seekg(0, std::ios::end);
  if (in.tellg() - rows_at < static_cast<std::streamoff>(width) * height * 4)
    throw ToolError(kExitInput, path + ": truncated PFM data");
  cv::Mat plane;
  try {
    plane = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ToolError(kExitInput, path + ": cannot decode: " + e.what());
  }
  if (plane.type() != CV_32FC1 || plane.cols != width || plane.rows != height)
    throw ToolError(kExitInput, path + ": OpenCV does not read it as a one-channel PFM");
  return plane;
}

}  // namespace banet::stereo
