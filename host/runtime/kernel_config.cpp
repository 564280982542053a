#include "host/runtime/kernel_config.h"

#include <algorithm>

#include "host/runtime/cl_error.h"

namespace banet {

void KernelConfig::validate() const {
  if (cb != 4 && cb != 8 && cb != 16)
    throw InvalidArgument("channel block must be 4, 8 or 16, got " + std::to_string(cb));
  if (storage == Storage::kImage && cb != 4)
    throw InvalidArgument(
        "image storage holds 4 channels per texel: it needs channel block 4, "
        "got " +
        std::to_string(cb));
  if (fp16_emulated && precision != Precision::kF16)
    throw InvalidArgument("fp16 emulation applies to the fp16 precision only");
}

std::string KernelConfig::name() const {
  std::string n = precision == Precision::kF32          ? "f32"
                  : precision == Precision::kF16Storage ? "f16s"
                  : fp16_emulated                       ? "f16e"
                                                        : "f16";
  n += "_cb" + std::to_string(cb);
  if (storage == Storage::kImage) n += "_img";
  if (muladd == MulAdd::kMad) n += "_mad";
  if (muladd == MulAdd::kFma) n += "_fma";
  if (tiles == TileClass::kGpu) n += "_gpu";
  if (tiles == TileClass::kCpu) n += "_cpu";
  if (conv3x3 == Conv3x3::kDirect) n += "_direct";
  if (conv3x3 == Conv3x3::kWinograd) n += "_wino";
  return n;
}

const char* precisionName(Precision p) {
  switch (p) {
    case Precision::kF32:
      return "fp32";
    case Precision::kF16Storage:
      return "fp16-storage";
    case Precision::kF16:
      return "fp16";
  }
  return "unknown";
}

const char* storageName(Storage s) {
  return s == Storage::kImage ? "image" : "buffer";
}

const char* mulAddName(MulAdd m) {
  return m == MulAdd::kFma ? "fma" : m == MulAdd::kMad ? "mad" : "auto";
}

const char* tileClassName(TileClass t) {
  return t == TileClass::kGpu ? "gpu" : t == TileClass::kCpu ? "cpu" : "auto";
}

const char* conv3x3Name(Conv3x3 a) {
  return a == Conv3x3::kDirect ? "direct" : a == Conv3x3::kWinograd ? "winograd" : "auto";
}

KernelConfig narrowLayout(const KernelConfig& config) {
  KernelConfig narrow = config;
  narrow.cb = std::min(config.cb, kNarrowBlock);
  return narrow;
}

KernelConfig parseConfigSpec(const std::string& spec, KernelConfig c) {
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    auto bad = [&]() {
      return InvalidArgument("config '" + spec + "': '" + item +
                             "' is not gpu, cpu, cb=4|8|16, storage=buffer|image, "
                             "precision=fp32|fp16-storage|fp16|fp16-emulated, "
                             "muladd=fma|mad|auto, tiles=cpu|gpu|auto or "
                             "conv3x3=direct|winograd|auto");
    };
    if (item == "gpu") {
      c.cb = 4, c.storage = Storage::kImage, c.tiles = TileClass::kGpu;
    } else if (item == "cpu") {
      c.cb = 16, c.storage = Storage::kBuffer, c.tiles = TileClass::kCpu;
    } else if (key == "cb" && (value == "4" || value == "8" || value == "16")) {
      c.cb = std::stoi(value);
    } else if (key == "storage" && (value == "buffer" || value == "image")) {
      c.storage = value == "image" ? Storage::kImage : Storage::kBuffer;
    } else if (key == "precision" && value == "fp32") {
      c.precision = Precision::kF32, c.fp16_emulated = false;
    } else if (key == "precision" && value == "fp16-storage") {
      c.precision = Precision::kF16Storage, c.fp16_emulated = false;
    } else if (key == "precision" && (value == "fp16" || value == "fp16-emulated")) {
      c.precision = Precision::kF16, c.fp16_emulated = value == "fp16-emulated";
    } else if (key == "muladd" && (value == "fma" || value == "mad" || value == "auto")) {
      c.muladd = value == "fma" ? MulAdd::kFma : value == "mad" ? MulAdd::kMad : MulAdd::kAuto;
    } else if (key == "tiles" && (value == "cpu" || value == "gpu" || value == "auto")) {
      c.tiles = value == "cpu"   ? TileClass::kCpu
                : value == "gpu" ? TileClass::kGpu
                                 : TileClass::kAuto;
    } else if (key == "conv3x3" && (value == "direct" || value == "winograd" || value == "auto")) {
      c.conv3x3 = value == "direct"     ? Conv3x3::kDirect
                  : value == "winograd" ? Conv3x3::kWinograd
                                        : Conv3x3::kAuto;
    } else {
      throw bad();
    }
  }
  return c;
}

KernelDefines::KernelDefines(std::initializer_list<std::pair<std::string, long>> values) {
  for (const auto& v : values) set(v.first, v.second);
}

KernelDefines& KernelDefines::set(const std::string& name, long value) {
  auto it =
      std::lower_bound(values_.begin(), values_.end(), name,
                       [](const auto& entry, const std::string& n) { return entry.first < n; });
  if (it != values_.end() && it->first == name)
    it->second = value;
  else
    values_.insert(it, {name, value});
  return *this;
}

std::string kernelBuildOptions(const KernelConfig& config, const KernelDefines& defines) {
  config.validate();
  if (config.muladd == MulAdd::kAuto || config.tiles == TileClass::kAuto)
    throw InvalidArgument("kernelBuildOptions: config " + config.name() + " is not resolved");
  const bool half_storage = config.halfStorage();
  // fp16 arithmetic uses half vectors; emulated fp16 computes in float and rounds (RND).
  const bool half_compute = config.precision == Precision::kF16 && !config.fp16_emulated;
  std::string o = std::string("-DFLT=") + (half_storage ? "half" : "float");
  o += std::string(" -DFLT_IS_HALF=") + (half_storage ? "1" : "0");
  o += std::string(" -DACC=") + (half_compute ? "half" : "float");
  o += std::string(" -DACC_IS_HALF=") + (half_compute ? "1" : "0");
  o += std::string(" -DFP16_EMULATED=") + (config.fp16_emulated ? "1" : "0");
  o += " -DCB=" + std::to_string(config.cb);
  o += std::string(" -DSTORAGE_IMAGE=") + (config.storage == Storage::kImage ? "1" : "0");
  o += std::string(" -DUSE_FMA=") + (config.muladd == MulAdd::kFma ? "1" : "0");
  o += std::string(" -DGPU_TILES=") + (config.tiles == TileClass::kGpu ? "1" : "0");
  for (const auto& [name, value] : defines.values())
    o += " -D" + name + "=" + std::to_string(value);
  return o;
}

}  // namespace banet
