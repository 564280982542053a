// IEEE 754 binary16 <-> float on the host (round to nearest even), for fp16 storage.
#pragma once

#include <cstdint>

namespace banet {

std::uint16_t floatToHalf(float value);
float halfToFloat(std::uint16_t bits);

}  // namespace banet
