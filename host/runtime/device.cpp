#include "host/runtime/device.h"

#include <CL/cl_ext.h>

#include <cstdlib>
#include <mutex>
#include <sstream>

#include "host/runtime/cl_error.h"

namespace banet::runtime {
namespace {

std::string platformString(cl_platform_id p, cl_platform_info what) {
  size_t size = 0;
  BANET_CL_CHECK(clGetPlatformInfo(p, what, 0, nullptr, &size));
  std::string s(size, '\0');
  BANET_CL_CHECK(clGetPlatformInfo(p, what, size, s.data(), nullptr));
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::string deviceString(cl_device_id d, cl_device_info what) {
  size_t size = 0;
  BANET_CL_CHECK(clGetDeviceInfo(d, what, 0, nullptr, &size));
  std::string s(size, '\0');
  BANET_CL_CHECK(clGetDeviceInfo(d, what, size, s.data(), nullptr));
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

template <typename T>
T deviceValue(cl_device_id d, cl_device_info what) {
  T value{};
  BANET_CL_CHECK(clGetDeviceInfo(d, what, sizeof(T), &value, nullptr));
  return value;
}

DeviceInfo queryDevice(cl_platform_id p, cl_device_id d, int pi, int di) {
  DeviceInfo info;
  info.platform = p;
  info.device = d;
  info.platform_index = pi;
  info.device_index = di;
  info.platform_name = platformString(p, CL_PLATFORM_NAME);
  info.platform_version = platformString(p, CL_PLATFORM_VERSION);
  info.name = deviceString(d, CL_DEVICE_NAME);
  info.vendor = deviceString(d, CL_DEVICE_VENDOR);
  info.device_version = deviceString(d, CL_DEVICE_VERSION);
  info.driver_version = deviceString(d, CL_DRIVER_VERSION);
  info.opencl_c_version = deviceString(d, CL_DEVICE_OPENCL_C_VERSION);
  info.extensions = deviceString(d, CL_DEVICE_EXTENSIONS);
  info.type = deviceValue<cl_device_type>(d, CL_DEVICE_TYPE);
  info.compute_units = deviceValue<cl_uint>(d, CL_DEVICE_MAX_COMPUTE_UNITS);
  info.max_clock_mhz = deviceValue<cl_uint>(d, CL_DEVICE_MAX_CLOCK_FREQUENCY);
  info.global_mem_bytes = deviceValue<cl_ulong>(d, CL_DEVICE_GLOBAL_MEM_SIZE);
  info.max_alloc_bytes = deviceValue<cl_ulong>(d, CL_DEVICE_MAX_MEM_ALLOC_SIZE);
  info.base_addr_align_bytes = deviceValue<cl_uint>(d, CL_DEVICE_MEM_BASE_ADDR_ALIGN) / 8u;
  info.local_mem_bytes = deviceValue<cl_ulong>(d, CL_DEVICE_LOCAL_MEM_SIZE);
  info.max_work_group_size = deviceValue<size_t>(d, CL_DEVICE_MAX_WORK_GROUP_SIZE);
  info.image_support = deviceValue<cl_bool>(d, CL_DEVICE_IMAGE_SUPPORT) == CL_TRUE;
  if (info.image_support) {
    info.image2d_max_width = deviceValue<size_t>(d, CL_DEVICE_IMAGE2D_MAX_WIDTH);
    info.image2d_max_height = deviceValue<size_t>(d, CL_DEVICE_IMAGE2D_MAX_HEIGHT);
  }
  info.fp16_compute = info.hasExtension("cl_khr_fp16");
  info.fma_native =
      (deviceValue<cl_device_fp_config>(d, CL_DEVICE_SINGLE_FP_CONFIG) & CL_FP_FMA) != 0;
  info.local_mem_dedicated =
      deviceValue<cl_device_local_mem_type>(d, CL_DEVICE_LOCAL_MEM_TYPE) == CL_LOCAL;
  info.native_float_width = deviceValue<cl_uint>(d, CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT);
  return info;
}

std::string listDevices(const std::vector<DeviceInfo>& devices) {
  if (devices.empty()) return "no OpenCL devices (is an ICD such as pocl-opencl-icd installed?)";
  std::string s = "available:";
  for (const auto& d : devices) s += " [" + d.id() + " " + d.typeName() + " " + d.name + "]";
  return s;
}

}  // namespace

bool DeviceInfo::hasExtension(const std::string& ext) const {
  std::istringstream words(extensions);
  std::string w;
  while (words >> w)
    if (w == ext) return true;
  return false;
}

std::string DeviceInfo::typeName() const {
  if (isGpu()) return "GPU";
  if (isCpu()) return "CPU";
  if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

std::string DeviceInfo::id() const {
  return std::to_string(platform_index) + ":" + std::to_string(device_index);
}

std::vector<DeviceInfo> discoverDevices() {
  // The ICD loader and PoCL initialise their platform lists on first use without a lock:
  // two threads discovering at once saw no platform or a NULL device string (found by
  // the API's two-thread test under ASan). The only process-wide state here, and it
  // guards state that is not ours.
  static std::mutex discovery;
  std::lock_guard<std::mutex> lock(discovery);
  opencl::requireOpenCl();  // dlopen build: no library is DeviceNotFound, naming what was tried
  cl_uint num_platforms = 0;
  cl_int err = clGetPlatformIDs(0, nullptr, &num_platforms);
  // ocl-icd reports "no platform" as CL_PLATFORM_NOT_FOUND_KHR (-1001): not an error here.
  if (err == CL_PLATFORM_NOT_FOUND_KHR || (err == CL_SUCCESS && num_platforms == 0)) return {};
  if (err != CL_SUCCESS) throw ClError(err, "clGetPlatformIDs");
  std::vector<cl_platform_id> platforms(num_platforms);
  BANET_CL_CHECK(clGetPlatformIDs(num_platforms, platforms.data(), nullptr));

  std::vector<DeviceInfo> devices;
  for (cl_uint pi = 0; pi < num_platforms; ++pi) {
    cl_uint num_devices = 0;
    err = clGetDeviceIDs(platforms[pi], CL_DEVICE_TYPE_ALL, 0, nullptr, &num_devices);
    if (err == CL_DEVICE_NOT_FOUND || (err == CL_SUCCESS && num_devices == 0)) continue;
    if (err != CL_SUCCESS) throw ClError(err, "clGetDeviceIDs");
    std::vector<cl_device_id> ids(num_devices);
    BANET_CL_CHECK(
        clGetDeviceIDs(platforms[pi], CL_DEVICE_TYPE_ALL, num_devices, ids.data(), nullptr));
    for (cl_uint di = 0; di < num_devices; ++di)
      devices.push_back(
          queryDevice(platforms[pi], ids[di], static_cast<int>(pi), static_cast<int>(di)));
  }
  return devices;
}

DeviceInfo deviceOf(cl_device_id device) {
  if (device == nullptr) throw InvalidArgument("the OpenCL device is NULL");
  for (const DeviceInfo& d : discoverDevices())
    if (d.device == device) return d;
  cl_platform_id platform = nullptr;
  const cl_int err =
      clGetDeviceInfo(device, CL_DEVICE_PLATFORM, sizeof(platform), &platform, nullptr);
  if (err != CL_SUCCESS)
    throw InvalidArgument("the OpenCL device is not a valid cl_device_id (clGetDeviceInfo: " +
                          clErrorName(err) + ")");
  return queryDevice(platform, device, -1, -1);
}

DeviceInfo selectDevice(const std::string& spec_arg) {
  std::string spec = spec_arg;
  bool from_env = false;
  if (spec.empty()) {
    const char* env = std::getenv("BANET_DEVICE");
    from_env = env != nullptr && *env != '\0';
    spec = from_env ? env : "auto";
  }
  const std::vector<DeviceInfo> devices = discoverDevices();
  auto firstOf = [&](bool (DeviceInfo::*is)() const) -> const DeviceInfo* {
    for (const auto& d : devices)
      if ((d.*is)()) return &d;
    return nullptr;
  };
  const DeviceInfo* found = nullptr;
  if (spec == "auto") {
    found = firstOf(&DeviceInfo::isGpu);
    if (found == nullptr) found = firstOf(&DeviceInfo::isCpu);
    if (found == nullptr && !devices.empty()) found = &devices.front();
  } else if (spec == "gpu") {
    found = firstOf(&DeviceInfo::isGpu);
  } else if (spec == "cpu") {
    found = firstOf(&DeviceInfo::isCpu);
  } else {
    int p = -1, d = -1;
    char tail = '\0';
    if (std::sscanf(spec.c_str(), "%d:%d%c", &p, &d, &tail) != 2 || p < 0 || d < 0) {
      const std::string problem = "' is not one of auto, gpu, cpu or PLATFORM:DEVICE (e.g. 0:0)";
      // The caller's own argument is a bad argument; the environment's is a device set-up
      // problem of the machine the caller cannot fix by changing its call.
      if (from_env) throw DeviceNotFound("environment variable BANET_DEVICE='" + spec + problem);
      throw InvalidArgument("device spec '" + spec + problem);
    }
    for (const auto& dev : devices)
      if (dev.platform_index == p && dev.device_index == d) found = &dev;
  }
  if (found == nullptr)
    throw DeviceNotFound("no OpenCL device matches '" + spec + "'; " + listDevices(devices));
  return *found;
}

std::string describeDevice(const DeviceInfo& d) {
  auto mib = [](std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; };
  std::ostringstream os;
  os << "[" << d.id() << "] " << d.name << " (" << d.typeName() << ")\n"
     << "  platform:          " << d.platform_name << " — " << d.platform_version << "\n"
     << "  vendor:            " << d.vendor << "\n"
     << "  device version:    " << d.device_version << "\n"
     << "  driver version:    " << d.driver_version << "\n"
     << "  OpenCL C:          " << d.opencl_c_version << "\n"
     << "  compute units:     " << d.compute_units << " @ " << d.max_clock_mhz << " MHz\n"
     << "  global memory:     " << mib(d.global_mem_bytes) << "\n"
     << "  max allocation:    " << mib(d.max_alloc_bytes) << "\n"
     << "  local memory:      " << (d.local_mem_bytes >> 10) << " KiB"
     << (d.local_mem_dedicated ? " (dedicated)" : " (in global memory)") << "\n"
     << "  max work-group:    " << d.max_work_group_size << "\n"
     << "  float vectors:     native " << d.native_float_width
     << (d.native_float_width == 1 ? " (work-items are SIMD lanes)" : " (SIMD within a work-item)")
     << "\n"
     << "  image2d:           ";
  if (d.image_support)
    os << d.image2d_max_width << " x " << d.image2d_max_height << "\n";
  else
    os << "not supported\n";
  os << "  fp16 compute:      " << (d.fp16_compute ? "yes (cl_khr_fp16)" : "no") << "\n"
     << "  native fma:        " << (d.fma_native ? "yes (kernels use fma)" : "no (kernels use mad)")
     << "\n"
     << "  fp16 storage:      yes (vload_half/vstore_half are core OpenCL 1.2)\n"
     << "  extensions:        " << d.extensions << "\n";
  return os.str();
}

}  // namespace banet::runtime
