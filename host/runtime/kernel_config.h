// Compile-time parameters every kernel family is built with (macros, never source copies).
#pragma once

#include <string>

namespace banet {

enum class Precision {
  kF32,         // fp32 storage, fp32 compute
  kF16Storage,  // fp16 storage (vload_half/vstore_half), fp32 accumulate
};

struct KernelConfig {
  Precision storage = Precision::kF32;
  // Channel block: the innermost tensor dimension and the vector width of the kernels.
  // 4 on GPUs (one RGBA texel), 16 on CPUs (see Runtime::defaultConfig, docs/layout.md).
  int cb = 8;

  // -DFLT=... -DFLT_IS_HALF=... -DACC=float -DCB=...: the macros of cl_kernels/common.clh.
  std::string buildOptions() const;
  std::size_t storageBytes() const { return storage == Precision::kF32 ? 4 : 2; }
  std::string name() const;  // e.g. "f32_cb8", used in test names
  bool operator==(const KernelConfig& o) const { return storage == o.storage && cb == o.cb; }
};

}  // namespace banet
