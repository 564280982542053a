#include "host/tensor/volume.h"

namespace banet {

std::string VolumeShape::str() const {
  return std::to_string(c) + "x" + std::to_string(d) + "x" + std::to_string(h) + "x" +
         std::to_string(w);
}

}  // namespace banet
