// The size a picture file's header claims, read without decoding it, so that readImage can
// refuse a header that claims more than the network takes before OpenCV allocates it (a
// 295-byte JPEG claiming 23848x32776 cost 2.3 GB: docs/reliability.md, fuzz finding 3).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace banet::stereo {

struct ClaimedSize {
  std::uint64_t width = 0, height = 0;
};

// PNG, JPEG, BMP, TIFF (first image), WebP (extended), Sun raster, and the PNM family with
// PFM. std::nullopt for another format, a truncated header or one this does not parse: the
// decoder then applies its own limits (OpenCV: 2^30 pixels).
std::optional<ClaimedSize> claimedImageSize(const std::string& path);

}  // namespace banet::stereo
