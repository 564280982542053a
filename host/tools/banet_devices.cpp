// banet_devices: lists every OpenCL platform/device with the capabilities BANet-CL uses,
// and which one the library would pick.
#include <cstdio>
#include <cstring>
#include <exception>

#include "host/runtime/device.h"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: banet_devices\n"
          "Prints every OpenCL device (name, vendor, versions, compute units, memory,\n"
          "image2d limits, fp16 support, extensions) and the device BANet-CL selects.\n"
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
    for (const auto& d : devices) std::printf("%s\n", banet::runtime::describeDevice(d).c_str());
    const auto chosen = banet::runtime::selectDevice();
    std::printf("selected: [%s] %s\n", chosen.id().c_str(), chosen.name.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "banet_devices: %s\n", e.what());
    return 5;
  }
}
