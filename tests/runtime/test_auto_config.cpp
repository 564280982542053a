// Tests of autoConfig (host/runtime/auto_config.h): the configuration `auto` picks follows
// the capabilities a device reports, shown on the drivers it was measured on.
#include "host/runtime/auto_config.h"

#include <gtest/gtest.h>

namespace banet::runtime {
namespace {

// What PoCL 3.1 reports on an x86 CPU (banet_devices): vectorises inside a work-item.
DeviceInfo poclLike() {
  DeviceInfo d;
  d.type = CL_DEVICE_TYPE_CPU;
  d.image_support = true;
  d.fma_native = true;
  d.local_mem_dedicated = false;
  d.native_float_width = 8;
  return d;
}

// What rusticl's llvmpipe reports: a CPU whose work-items are SIMD lanes, no native FMA.
DeviceInfo llvmpipeLike() {
  DeviceInfo d = poclLike();
  d.fma_native = false;
  d.native_float_width = 1;
  return d;
}

// A mobile GPU as Adreno reports itself: GPU type, dedicated local memory, images.
DeviceInfo mobileGpuLike() {
  DeviceInfo d = poclLike();
  d.type = CL_DEVICE_TYPE_GPU;
  d.local_mem_dedicated = true;
  d.native_float_width = 1;
  return d;
}

// What autoConfig must give, field by field (fp32 always).
void expectConfig(const KernelConfig& c, int cb, Storage storage, TileClass tiles, MulAdd muladd) {
  EXPECT_EQ(c.cb, cb);
  EXPECT_EQ(c.storage, storage);
  EXPECT_EQ(c.tiles, tiles);
  EXPECT_EQ(c.muladd, muladd);
  EXPECT_EQ(c.precision, Precision::kF32);
}

TEST(AutoConfig, VectorisingCpuDriverGetsWideBlockedBuffers) {
  expectConfig(autoConfig(poclLike()), 16, Storage::kBuffer, TileClass::kCpu, MulAdd::kFma);
}

// A few CPU threads: big register tiles; fma() is emulated in software there, so mad.
TEST(AutoConfig, CpuDriverWithSimdWorkItemsGetsImagesAndCpuTiles) {
  expectConfig(autoConfig(llvmpipeLike()), 4, Storage::kImage, TileClass::kCpu, MulAdd::kMad);
}

TEST(AutoConfig, GpuGetsImagesAndGpuTiles) {
  expectConfig(autoConfig(mobileGpuLike()), 4, Storage::kImage, TileClass::kGpu, MulAdd::kFma);
}

TEST(AutoConfig, DedicatedLocalMemoryCountsAsGpuEvenWhenTypedOtherwise) {
  DeviceInfo d = poclLike();
  d.type = CL_DEVICE_TYPE_ACCELERATOR;
  d.local_mem_dedicated = true;
  const KernelConfig c = autoConfig(d);
  EXPECT_EQ(c.tiles, TileClass::kGpu);
  EXPECT_EQ(c.cb, 4);
}

TEST(AutoConfig, NoImageSupportKeepsBuffersAtTheSameBlock) {
  DeviceInfo gpu = mobileGpuLike();
  gpu.image_support = false;
  EXPECT_EQ(autoConfig(gpu).storage, Storage::kBuffer);
  EXPECT_EQ(autoConfig(gpu).cb, 4);
  DeviceInfo cpu = llvmpipeLike();
  cpu.image_support = false;
  EXPECT_EQ(autoConfig(cpu).storage, Storage::kBuffer);
  EXPECT_EQ(autoConfig(cpu).cb, 4);
}

}  // namespace
}  // namespace banet::runtime
