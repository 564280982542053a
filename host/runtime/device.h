// OpenCL device discovery, selection by spec string, and a capability report.
#pragma once

#include "host/runtime/opencl.h"

#include <cstdint>
#include <string>
#include <vector>

namespace banet::runtime {

struct DeviceInfo {
  cl_platform_id platform = nullptr;
  cl_device_id device = nullptr;
  int platform_index = 0;
  int device_index = 0;
  std::string platform_name;
  std::string platform_version;
  std::string name;
  std::string vendor;
  std::string device_version;
  std::string driver_version;
  std::string opencl_c_version;
  cl_device_type type = 0;
  cl_uint compute_units = 0;
  cl_uint max_clock_mhz = 0;
  std::uint64_t global_mem_bytes = 0;
  std::uint64_t max_alloc_bytes = 0;
  // CL_DEVICE_MEM_BASE_ADDR_ALIGN in bytes: a sub-buffer's origin must be a multiple of it.
  std::uint64_t base_addr_align_bytes = 0;
  std::uint64_t local_mem_bytes = 0;
  std::size_t max_work_group_size = 0;
  bool image_support = false;
  std::size_t image2d_max_width = 0;
  std::size_t image2d_max_height = 0;
  bool fp16_compute = false;         // cl_khr_fp16: half arithmetic in kernels
  bool fma_native = false;           // CL_FP_FMA in CL_DEVICE_SINGLE_FP_CONFIG: fma() is hardware
  bool local_mem_dedicated = false;  // CL_DEVICE_LOCAL_MEM_TYPE is CL_LOCAL (not global)
  // CL_DEVICE_NATIVE_VECTOR_WIDTH_FLOAT: 1 where the driver runs work-items as SIMD lanes
  // (GPUs, rusticl's llvmpipe), the SIMD width where it vectorises within one (PoCL: 8).
  cl_uint native_float_width = 1;
  std::string extensions;

  bool isGpu() const { return (type & CL_DEVICE_TYPE_GPU) != 0; }
  bool isCpu() const { return (type & CL_DEVICE_TYPE_CPU) != 0; }
  bool hasExtension(const std::string& ext) const;
  std::string typeName() const;
  // "platform:device" indices, the form an explicit spec uses.
  std::string id() const;
};

// Every device of every platform; an empty list when there is no ICD or platform.
std::vector<DeviceInfo> discoverDevices();

// Spec grammar: "auto" (first GPU, else first CPU, else first device), "gpu", "cpu",
// or "P:D" (platform index, device index). An empty spec reads env BANET_DEVICE and
// falls back to "auto": an explicit argument always wins over the environment.
// Throws DeviceNotFound (with what exists) or InvalidArgument (bad spec).
DeviceInfo selectDevice(const std::string& spec = {});

// The DeviceInfo of an application's device (banet_create_cl): indices as discoverDevices
// lists it (-1, -1 when it is not among them, e.g. a sub-device). Throws InvalidArgument
// when `device` is not a valid cl_device_id.
DeviceInfo deviceOf(cl_device_id device);

// Multi-line human-readable report of one device.
std::string describeDevice(const DeviceInfo& info);

}  // namespace banet::runtime
