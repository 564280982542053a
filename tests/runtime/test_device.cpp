// Tests of device discovery and selection (host/runtime/device.cpp).
#include "host/runtime/device.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "host/runtime/cl_error.h"
#include "tests/support/scoped_env.h"

namespace banet::runtime {
namespace {

using test::ScopedEnv;

TEST(Device, DiscoversAtLeastOneDeviceWithCapabilities) {
  const auto devices = discoverDevices();
  ASSERT_FALSE(devices.empty()) << "no OpenCL device: install pocl-opencl-icd";
  for (const auto& d : devices) {
    EXPECT_FALSE(d.name.empty());
    EXPECT_GT(d.compute_units, 0u);
    EXPECT_GT(d.max_alloc_bytes, 0u);
    EXPECT_GT(d.global_mem_bytes, 0u);
    EXPECT_NE(describeDevice(d).find("compute units"), std::string::npos);
  }
}

TEST(Device, SelectsBySpec) {
  const auto devices = discoverDevices();
  ASSERT_FALSE(devices.empty());
  const DeviceInfo chosen = selectDevice("auto");
  const auto& first = devices.front();
  EXPECT_EQ(selectDevice(first.id()).name, first.name);
  if (first.isCpu()) {
    EXPECT_TRUE(selectDevice("cpu").isCpu());
  }
  bool any_gpu = false;
  for (const auto& d : devices) any_gpu = any_gpu || d.isGpu();
  EXPECT_EQ(chosen.isGpu(), any_gpu) << "auto prefers a GPU when there is one";
}

TEST(Device, RejectsBadAndUnmatchedSpecs) {
  EXPECT_THROW(selectDevice("fastest"), InvalidArgument);
  EXPECT_THROW(selectDevice("1:"), InvalidArgument);
  EXPECT_THROW(selectDevice("0:0x"), InvalidArgument);
  try {
    selectDevice("99:0");
    FAIL() << "99:0 should not exist";
  } catch (const DeviceNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("available"), std::string::npos)
        << "the error lists what exists: " << e.what();
  }
}

// A bad spec in the environment is a device problem; the same as an argument is a bad
// argument (tests/api: BANET_DEVICE_NOT_FOUND against BANET_INVALID_ARGUMENT).
TEST(Device, BadSpecInTheEnvironmentIsDeviceNotFound) {
  const ScopedEnv env("BANET_DEVICE", "0:-1");
  EXPECT_THROW(selectDevice(), DeviceNotFound);
  EXPECT_THROW(selectDevice("0:-1"), InvalidArgument);
}

TEST(Device, EnvironmentIsTheDefaultAndAnExplicitSpecWins) {
  const auto devices = discoverDevices();
  ASSERT_FALSE(devices.empty());
  {
    ScopedEnv env("BANET_DEVICE", "99:0");
    EXPECT_THROW(selectDevice(), DeviceNotFound);
    EXPECT_EQ(selectDevice(devices.front().id()).name, devices.front().name);
  }
  EXPECT_NO_THROW(selectDevice());
}

TEST(ClErrorNames, NamesKnownAndUnknownCodes) {
  EXPECT_EQ(clErrorName(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES");
  EXPECT_EQ(clErrorName(CL_INVALID_KERNEL_ARGS), "CL_INVALID_KERNEL_ARGS");
  EXPECT_EQ(clErrorName(-9999), "CL_UNKNOWN_ERROR(-9999)");
  const ClError e(CL_INVALID_VALUE, "clFoo(x)");
  EXPECT_EQ(std::string(e.what()), "clFoo(x) failed: CL_INVALID_VALUE");
  EXPECT_EQ(e.code(), CL_INVALID_VALUE);
}

}  // namespace
}  // namespace banet::runtime
