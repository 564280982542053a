#include "host/runtime/program_build.h"

#include "host/runtime/cl_error.h"

namespace banet::runtime {
namespace {

std::string buildLog(cl_program program, cl_device_id device) {
  size_t size = 0;
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size) != CL_SUCCESS)
    return "(build log unavailable)";
  std::string log(size, '\0');
  if (clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr) !=
      CL_SUCCESS)
    return "(build log unavailable)";
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

}  // namespace

ProgramHandle buildFromSource(cl_context context, cl_device_id device, const std::string& family,
                              const std::string& source, const std::string& options) {
  const char* text = source.c_str();
  const size_t length = source.size();
  cl_int err = CL_SUCCESS;
  ProgramHandle program(clCreateProgramWithSource(context, 1, &text, &length, &err));
  if (err != CL_SUCCESS) throw ClError(err, "clCreateProgramWithSource(" + family + ".cl)");
  err = clBuildProgram(program.get(), 1, &device, options.c_str(), nullptr, nullptr);
  if (err != CL_SUCCESS)
    throw ClError(err, "clBuildProgram(" + family + ".cl, \"" + options + "\")",
                  buildLog(program.get(), device));
  return program;
}

ProgramHandle buildFromBinary(cl_context context, cl_device_id device,
                              const std::vector<unsigned char>& binary, const std::string& options,
                              std::string& problem) {
  const unsigned char* bytes = binary.data();
  const size_t size = binary.size();
  cl_int binary_status = CL_SUCCESS;
  cl_int err = CL_SUCCESS;
  ProgramHandle program(
      clCreateProgramWithBinary(context, 1, &device, &size, &bytes, &binary_status, &err));
  if (err != CL_SUCCESS || binary_status != CL_SUCCESS) {
    problem = "clCreateProgramWithBinary: " + clErrorName(err != CL_SUCCESS ? err : binary_status);
    return {};
  }
  err = clBuildProgram(program.get(), 1, &device, options.c_str(), nullptr, nullptr);
  if (err != CL_SUCCESS) {
    problem = "clBuildProgram of the cached binary: " + clErrorName(err);
    return {};
  }
  return program;
}

std::vector<unsigned char> programBinary(cl_program program, std::string& problem) {
  size_t size = 0;
  cl_int err = clGetProgramInfo(program, CL_PROGRAM_BINARY_SIZES, sizeof(size), &size, nullptr);
  if (err != CL_SUCCESS) {
    problem = "clGetProgramInfo(CL_PROGRAM_BINARY_SIZES): " + clErrorName(err);
    return {};
  }
  if (size == 0) {
    problem = "the driver returns no program binary";
    return {};
  }
  std::vector<unsigned char> binary(size);
  unsigned char* dst = binary.data();
  err = clGetProgramInfo(program, CL_PROGRAM_BINARIES, sizeof(dst), &dst, nullptr);
  if (err != CL_SUCCESS) {
    problem = "clGetProgramInfo(CL_PROGRAM_BINARIES): " + clErrorName(err);
    return {};
  }
  return binary;
}

}  // namespace banet::runtime
