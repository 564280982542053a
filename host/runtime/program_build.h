// Building one OpenCL program for one device, from source or from a driver binary.
#pragma once

#include "host/runtime/opencl.h"

#include <string>
#include <vector>

#include "host/runtime/cl_handle.h"

namespace banet::runtime {

// Compiles source; a failure throws ClError naming the call and carrying the build log.
ProgramHandle buildFromSource(cl_context context, cl_device_id device, const std::string& family,
                              const std::string& source, const std::string& options);

// Loads and builds a binary the same driver produced earlier. Returns an empty handle and
// sets problem when the driver refuses it (another driver, corrupt): the caller then
// builds from source. Never throws for a refused binary.
ProgramHandle buildFromBinary(cl_context context, cl_device_id device,
                              const std::vector<unsigned char>& binary, const std::string& options,
                              std::string& problem);

// The device binary of a built program; empty with problem set when the driver has none.
std::vector<unsigned char> programBinary(cl_program program, std::string& problem);

}  // namespace banet::runtime
