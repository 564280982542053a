#include "host/runtime/kernel_config.h"

#include "host/runtime/cl_error.h"

namespace banet {

std::string KernelConfig::buildOptions() const {
  if (cb != 4 && cb != 8 && cb != 16)
    throw InvalidArgument("channel block must be 4, 8 or 16, got " + std::to_string(cb));
  const bool half = storage == Precision::kF16Storage;
  return std::string("-DFLT=") + (half ? "half" : "float") +
         " -DFLT_IS_HALF=" + (half ? "1" : "0") + " -DACC=float -DCB=" + std::to_string(cb);
}

std::string KernelConfig::name() const {
  return std::string(storage == Precision::kF32 ? "f32" : "f16s") + "_cb" + std::to_string(cb);
}

}  // namespace banet
