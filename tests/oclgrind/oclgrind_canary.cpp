// Provokes one kind of Oclgrind diagnostic on purpose, so the oclgrind label proves that
// its failure patterns (tests/oclgrind/CMakeLists.txt) still match what this Oclgrind prints.
// Usage: oclgrind --data-races --uninitialized --check-api oclgrind_canary oob|race|uninit|api
#include "host/runtime/opencl.h"

#include <cstdio>
#include <cstring>

namespace {

const char* kSource =
    "kernel void oob(global float* a) { a[get_global_id(0) + 16] = 1.0f; }\n"
    "kernel void race(global float* a) { a[0] = (float)get_global_id(0); }\n"
    "kernel void uninit(global const float* a, global float* b) {\n"
    "  const size_t i = get_global_id(0);\n"
    "  b[i] = a[i] > 0.5f ? 1.0f : 2.0f;\n"
    "}\n";

int fail(const char* what, cl_int err) {
  std::fprintf(stderr, "oclgrind_canary: %s failed (%d)\n", what, err);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const char* mode = argc == 2 ? argv[1] : "";
  if (std::strcmp(mode, "oob") != 0 && std::strcmp(mode, "race") != 0 &&
      std::strcmp(mode, "uninit") != 0 && std::strcmp(mode, "api") != 0) {
    std::fprintf(stderr, "usage: oclgrind_canary oob|race|uninit|api\n");
    return 2;
  }
  cl_platform_id platform = nullptr;
  cl_device_id device = nullptr;
  cl_int err = clGetPlatformIDs(1, &platform, nullptr);
  if (err != CL_SUCCESS) return fail("clGetPlatformIDs", err);
  err = clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 1, &device, nullptr);
  if (err != CL_SUCCESS) return fail("clGetDeviceIDs", err);
  cl_context context = clCreateContext(nullptr, 1, &device, nullptr, nullptr, &err);
  if (err != CL_SUCCESS) return fail("clCreateContext", err);
  cl_command_queue queue = clCreateCommandQueue(context, device, 0, &err);
  if (err != CL_SUCCESS) return fail("clCreateCommandQueue", err);
  cl_mem a = clCreateBuffer(context, CL_MEM_READ_WRITE, 16 * sizeof(float), nullptr, &err);
  cl_mem b = clCreateBuffer(context, CL_MEM_READ_WRITE, 16 * sizeof(float), nullptr, &err);
  if (err != CL_SUCCESS) return fail("clCreateBuffer", err);

  if (std::strcmp(mode, "api") == 0) {  // a read past the end of the buffer
    float host[16];
    err = clEnqueueReadBuffer(queue, a, CL_TRUE, 8, sizeof(host), host, 0, nullptr, nullptr);
    std::printf("oclgrind_canary: out-of-range read returned %d\n", err);
  } else {
    cl_program program = clCreateProgramWithSource(context, 1, &kSource, nullptr, &err);
    if (err != CL_SUCCESS) return fail("clCreateProgramWithSource", err);
    err = clBuildProgram(program, 1, &device, "", nullptr, nullptr);
    if (err != CL_SUCCESS) return fail("clBuildProgram", err);
    cl_kernel kernel = clCreateKernel(program, mode, &err);
    if (err != CL_SUCCESS) return fail("clCreateKernel", err);
    err = clSetKernelArg(kernel, 0, sizeof(a), &a);
    if (err == CL_SUCCESS && std::strcmp(mode, "uninit") == 0)
      err = clSetKernelArg(kernel, 1, sizeof(b), &b);
    if (err != CL_SUCCESS) return fail("clSetKernelArg", err);
    const std::size_t global = 16, local = 4;
    err = clEnqueueNDRangeKernel(queue, kernel, 1, nullptr, &global, &local, 0, nullptr, nullptr);
    if (err != CL_SUCCESS) return fail("clEnqueueNDRangeKernel", err);
    clFinish(queue);
    clReleaseKernel(kernel);
    clReleaseProgram(program);
  }
  clReleaseMemObject(b);
  clReleaseMemObject(a);
  clReleaseCommandQueue(queue);
  clReleaseContext(context);
  std::printf("oclgrind_canary: %s done\n", mode);
  return 0;
}
