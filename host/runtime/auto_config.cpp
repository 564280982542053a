#include "host/runtime/auto_config.h"

namespace banet::runtime {

KernelConfig autoConfig(const DeviceInfo& device) {
  const bool many_cores = device.isGpu() || device.local_mem_dedicated;
  const bool lanes_are_work_items = many_cores || device.native_float_width == 1;
  KernelConfig config;
  config.tiles = many_cores ? TileClass::kGpu : TileClass::kCpu;
  config.cb = lanes_are_work_items ? 4 : 16;
  config.storage =
      lanes_are_work_items && device.image_support ? Storage::kImage : Storage::kBuffer;
  config.muladd = device.fma_native ? MulAdd::kFma : MulAdd::kMad;
  return config;
}

}  // namespace banet::runtime
