#include "stereo/image_header.h"

#include <cctype>
#include <cstring>
#include <fstream>

namespace banet::stereo {
namespace {

// The file's bytes at an offset, read on demand; past the end reads as "no header".
class HeaderBytes {
 public:
  explicit HeaderBytes(const std::string& path) : file_(path, std::ios::binary) {}
  bool open() const { return file_.is_open(); }

  bool read(std::uint64_t offset, void* out, std::size_t n) {
    file_.clear();
    file_.seekg(static_cast<std::streamoff>(offset));
    file_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    return file_.gcount() == static_cast<std::streamsize>(n);
  }
  std::optional<std::uint64_t> unsignedAt(std::uint64_t offset, int bytes, bool big_endian) {
    unsigned char b[4];
    if (bytes > 4 || !read(offset, b, static_cast<std::size_t>(bytes))) return std::nullopt;
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i)
      v |= std::uint64_t{b[big_endian ? bytes - 1 - i : i]} << (8 * i);
    return v;
  }
  template <std::size_t N>
  bool startsWith(const char (&magic)[N]) {  // every byte of the literal but its final NUL
    char head[N - 1];
    return read(0, head, N - 1) && std::memcmp(head, magic, N - 1) == 0;
  }

 private:
  std::ifstream file_;
};

std::optional<ClaimedSize> sizeOf(std::optional<std::uint64_t> w, std::optional<std::uint64_t> h) {
  if (!w || !h) return std::nullopt;
  return ClaimedSize{*w, *h};
}

std::optional<ClaimedSize> png(HeaderBytes& f) {
  if (!f.startsWith("\x89PNG\r\n\x1a\n")) return std::nullopt;
  char chunk[4];
  if (!f.read(12, chunk, 4) || std::memcmp(chunk, "IHDR", 4) != 0) return std::nullopt;
  return sizeOf(f.unsignedAt(16, 4, true), f.unsignedAt(20, 4, true));
}

// Segments up to the first start-of-frame (SOF0..SOF15 but DHT, JPG and DAC).
std::optional<ClaimedSize> jpeg(HeaderBytes& f) {
  if (!f.startsWith("\xff\xd8")) return std::nullopt;
  std::uint64_t at = 2;
  for (int segments = 0; segments < 4096; ++segments) {
    const auto ff = f.unsignedAt(at, 1, true);
    if (!ff || *ff != 0xff) return std::nullopt;
    std::optional<std::uint64_t> marker;
    do marker = f.unsignedAt(++at, 1, true);
    while (marker && *marker == 0xff);  // fill bytes
    if (!marker) return std::nullopt;
    ++at;
    const std::uint64_t m = *marker;
    if (m == 0x01 || m == 0xd8 || (m >= 0xd0 && m <= 0xd7)) continue;  // no length
    if (m == 0xd9 || m == 0xda) return std::nullopt;  // end, or scan data before a frame
    const auto length = f.unsignedAt(at, 2, true);
    if (!length || *length < 2) return std::nullopt;
    if (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc) {
      const auto h = f.unsignedAt(at + 3, 2, true), w = f.unsignedAt(at + 5, 2, true);
      if (h && *h == 0) return std::nullopt;  // the height comes later (DNL)
      return sizeOf(w, h);
    }
    at += *length;
  }
  return std::nullopt;
}

std::optional<ClaimedSize> bmp(HeaderBytes& f) {
  if (!f.startsWith("BM")) return std::nullopt;
  const auto dib = f.unsignedAt(14, 4, false);
  if (!dib) return std::nullopt;
  if (*dib == 12) return sizeOf(f.unsignedAt(18, 2, false), f.unsignedAt(20, 2, false));
  const auto w = f.unsignedAt(18, 4, false), h = f.unsignedAt(22, 4, false);
  if (!w || !h || (*w & 0x80000000u)) return std::nullopt;
  // A negative height is a top-down picture of |height| rows.
  const std::uint64_t rows = (*h & 0x80000000u) ? (0x100000000ull - *h) : *h;
  return ClaimedSize{*w, rows};
}

// ImageWidth (256) and ImageLength (257) of the first directory; classic TIFF only.
std::optional<ClaimedSize> tiff(HeaderBytes& f) {
  bool big_endian;
  if (f.startsWith("II*\0"))
    big_endian = false;
  else if (f.startsWith("MM\0*"))
    big_endian = true;
  else
    return std::nullopt;
  const auto directory = f.unsignedAt(4, 4, big_endian);
  if (!directory) return std::nullopt;
  const auto entries = f.unsignedAt(*directory, 2, big_endian);
  if (!entries) return std::nullopt;
  std::optional<std::uint64_t> w, h;
  for (std::uint64_t i = 0; i < *entries && !(w && h); ++i) {
    const std::uint64_t entry = *directory + 2 + 12 * i;
    const auto tag = f.unsignedAt(entry, 2, big_endian),
               type = f.unsignedAt(entry + 2, 2, big_endian);
    if (!tag || !type) return std::nullopt;
    if (*tag != 256 && *tag != 257) continue;
    std::optional<std::uint64_t> value;
    if (*type == 3)
      value = f.unsignedAt(entry + 8, 2, big_endian);  // SHORT
    else if (*type == 4)
      value = f.unsignedAt(entry + 8, 4, big_endian);  // LONG
    else
      return std::nullopt;
    (*tag == 256 ? w : h) = value;
  }
  return sizeOf(w, h);
}

std::optional<ClaimedSize> webp(HeaderBytes& f) {
  char riff[4], form[4], chunk[4];
  if (!f.read(0, riff, 4) || std::memcmp(riff, "RIFF", 4) != 0 || !f.read(8, form, 4) ||
      std::memcmp(form, "WEBP", 4) != 0 || !f.read(12, chunk, 4))
    return std::nullopt;
  if (std::memcmp(chunk, "VP8X", 4) == 0) {  // canvas width - 1, height - 1: 24 bits each
    const auto w = f.unsignedAt(24, 3, false), h = f.unsignedAt(27, 3, false);
    return w && h ? std::optional<ClaimedSize>(ClaimedSize{*w + 1, *h + 1}) : std::nullopt;
  }
  if (std::memcmp(chunk, "VP8L", 4) == 0) {  // 14 bits each after the 0x2f signature
    const auto bits = f.unsignedAt(21, 4, false);
    if (!bits) return std::nullopt;
    return ClaimedSize{(*bits & 0x3fff) + 1, ((*bits >> 14) & 0x3fff) + 1};
  }
  if (std::memcmp(chunk, "VP8 ", 4) == 0) {  // key frame: 14 bits each, 2 bits of scale
    const auto w = f.unsignedAt(26, 2, false), h = f.unsignedAt(28, 2, false);
    return w && h ? std::optional<ClaimedSize>(ClaimedSize{*w & 0x3fff, *h & 0x3fff})
                  : std::nullopt;
  }
  return std::nullopt;
}

std::optional<ClaimedSize> sunRaster(HeaderBytes& f) {
  if (!f.startsWith("\x59\xa6\x6a\x95")) return std::nullopt;
  return sizeOf(f.unsignedAt(4, 4, true), f.unsignedAt(8, 4, true));
}

// P1..P6 (with # comments) and PF / Pf: the magic, then width and height as text.
std::optional<ClaimedSize> netpbm(HeaderBytes& f) {
  char head[512] = {};
  std::size_t n = 0;
  while (n < sizeof head && f.read(n, head + n, 1)) ++n;
  if (n < 2 || head[0] != 'P') return std::nullopt;
  const bool pfm = head[1] == 'F' || head[1] == 'f';
  if (!pfm && !(head[1] >= '1' && head[1] <= '6')) return std::nullopt;
  std::size_t at = 2;
  std::uint64_t values[2];
  for (std::uint64_t& value : values) {
    for (;;) {  // white space and, in PNM, comments up to the end of their line
      while (at < n && std::isspace(static_cast<unsigned char>(head[at]))) ++at;
      if (pfm || at >= n || head[at] != '#') break;
      while (at < n && head[at] != '\n' && head[at] != '\r') ++at;
    }
    if (at >= n || !std::isdigit(static_cast<unsigned char>(head[at]))) return std::nullopt;
    value = 0;
    for (int digits = 0; at < n && std::isdigit(static_cast<unsigned char>(head[at])); ++at) {
      if (++digits > 12) return std::nullopt;  // past any size worth reading
      value = value * 10 + static_cast<std::uint64_t>(head[at] - '0');
    }
  }
  return ClaimedSize{values[0], values[1]};
}

}  // namespace

std::optional<ClaimedSize> claimedImageSize(const std::string& path) {
  HeaderBytes f(path);
  if (!f.open()) return std::nullopt;
  for (auto parse : {png, jpeg, bmp, tiff, webp, sunRaster, netpbm})
    if (auto size = parse(f)) return size;
  return std::nullopt;
}

}  // namespace banet::stereo
