// banet_devices: lists every OpenCL platform/device with the capabilities BANet-CL uses,
// the kernel configuration `auto` picks on each, and which device the library would pick.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "host/runtime/device.h"
#include "host/runtime/kernel_config.h"
#include "host/runtime/opencl.h"
#include "host/runtime/runtime.h"

namespace {

// "f32_cb16_fma_cpu (fp32, buffer storage, cb 16, fma, cpu tiles)": Runtime::defaultConfig
// on the device (env BANET_CONFIG included, as the library would use it), resolved; or
// "n/a (why)" when no runtime can be made there.
std::string describeAutoConfig(const banet::runtime::DeviceInfo& device) {
  try {
    banet::runtime::RuntimeOptions options;
    options.device = device.id();
    const banet::runtime::Runtime rt(options);
    const banet::KernelConfig c = rt.resolve(rt.defaultConfig());
    std::string precision = banet::precisionName(c.precision);
    if (c.fp16_emulated) precision += " (emulated)";
    std::string text = c.name() + " (" + precision + ", " + banet::storageName(c.storage) +
                       " storage, cb " + std::to_string(c.cb) + ", " + banet::mulAddName(c.muladd) +
                       ", " + banet::tileClassName(c.tiles) + " tiles)";
    const char* env = std::getenv("BANET_CONFIG");
    if (env != nullptr && env[0] != '\0') text += " with BANET_CONFIG=" + std::string(env);
    return text;
  } catch (const std::exception& e) {
    return std::string("n/a (") + e.what() + ")";
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: banet_devices\n"
          "Prints every OpenCL device (name, vendor, versions, compute units, memory,\n"
          "image2d limits, fp16 support, native FMA, extensions), the kernel configuration\n"
          "BANet-CL picks there by default (auto config: precision, storage, channel block,\n"
          "multiply-add, tile class; env BANET_CONFIG changes it) and the device BANet-CL\n"
          "selects, and where the OpenCL entry points come from (the library linked at\n"
          "build time, or the one a BANET_OPENCL_DLOPEN build opened: env\n"
          "BANET_OPENCL_LIBRARY names it, else libOpenCL.so, libOpenCL.so.1 and on\n"
          "Android the vendor paths are tried).\n"
          "Selection: env BANET_DEVICE = auto | gpu | cpu | PLATFORM:DEVICE (default auto:\n"
          "first GPU, else first CPU).\n");
      return 0;
    }
    std::fprintf(stderr, "banet_devices: unknown argument '%s' (try --help)\n", argv[i]);
    return 2;
  }
  try {
    const auto devices = banet::runtime::discoverDevices();
    if (devices.empty()) {
      std::fprintf(stderr,
                   "banet_devices: no OpenCL device found. On Debian: apt-get install "
                   "pocl-opencl-icd ocl-icd-opencl-dev\n");
      return 5;
    }
    for (const auto& d : devices)
      std::printf("%s  auto config:       %s\n\n", banet::runtime::describeDevice(d).c_str(),
                  describeAutoConfig(d).c_str());
    const auto chosen = banet::runtime::selectDevice();
    std::printf("selected: [%s] %s\n", chosen.id().c_str(), chosen.name.c_str());
    std::printf("OpenCL library: %s\n", banet::opencl::openClLibrary().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "banet_devices: %s\n", e.what());
    return 5;
  }
}
