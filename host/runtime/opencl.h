// The one include for OpenCL inside libbanet, its tools and tests.
//
// Default build: the library links libOpenCL (the ICD loader) and these are the plain API.
// BANET_OPENCL_DLOPEN build (Android's default; CMake option BANET_OPENCL_DLOPEN): the
// library has no link-time dependency on libOpenCL. Each cl* name used below becomes a call
// through a table of entry points that opencl_loader.cpp fills from a library opened at run
// time (candidates in opencl_loader.h). A name missing from the list fails to link in that
// build, so the list cannot silently fall behind the code.
#pragma once

#include <CL/cl.h>

#include <string>

// Every OpenCL entry point libbanet calls.
#define BANET_OPENCL_ENTRY_POINTS(X) \
  X(clGetPlatformIDs)                \
  X(clGetPlatformInfo)               \
  X(clGetDeviceIDs)                  \
  X(clGetDeviceInfo)                 \
  X(clCreateContext)                 \
  X(clReleaseContext)                \
  X(clRetainContext)                 \
  X(clGetContextInfo)                \
  X(clRetainCommandQueue)            \
  X(clGetCommandQueueInfo)           \
  X(clGetMemObjectInfo)              \
  X(clGetImageInfo)                  \
  X(clEnqueueBarrierWithWaitList)    \
  X(clEnqueueMarkerWithWaitList)     \
  X(clCreateCommandQueue)            \
  X(clReleaseCommandQueue)           \
  X(clFinish)                        \
  X(clCreateBuffer)                  \
  X(clCreateSubBuffer)               \
  X(clCreateImage)                   \
  X(clReleaseMemObject)              \
  X(clCreateProgramWithSource)       \
  X(clCreateProgramWithBinary)       \
  X(clBuildProgram)                  \
  X(clGetProgramInfo)                \
  X(clGetProgramBuildInfo)           \
  X(clReleaseProgram)                \
  X(clCreateKernel)                  \
  X(clSetKernelArg)                  \
  X(clGetKernelWorkGroupInfo)        \
  X(clReleaseKernel)                 \
  X(clEnqueueNDRangeKernel)          \
  X(clEnqueueReadBuffer)             \
  X(clEnqueueWriteBuffer)            \
  X(clEnqueueReadBufferRect)         \
  X(clEnqueueWriteBufferRect)        \
  X(clEnqueueFillBuffer)             \
  X(clEnqueueReadImage)              \
  X(clEnqueueWriteImage)             \
  X(clEnqueueFillImage)              \
  X(clFlush)                         \
  X(clWaitForEvents)                 \
  X(clGetEventInfo)                  \
  X(clGetEventProfilingInfo)         \
  X(clReleaseEvent)

namespace banet::opencl {

#if BANET_OPENCL_DLOPEN
struct EntryPoints {
#define BANET_OPENCL_MEMBER(name) decltype(&::name) name = nullptr;
  BANET_OPENCL_ENTRY_POINTS(BANET_OPENCL_MEMBER)
#undef BANET_OPENCL_MEMBER
};

// The table, loading the library on first use (opencl_loader.h). Throws DeviceNotFound,
// naming every path tried and why each failed, when no candidate is a usable OpenCL.
const EntryPoints& entryPoints();
#endif

// Makes sure OpenCL can be called: a no-op when libbanet links libOpenCL; in the dlopen
// build it loads the library (or throws DeviceNotFound as entryPoints() does).
void requireOpenCl();

// Where the entry points come from: "linked at build time" or the path of the library the
// dlopen build loaded ("" while none is loaded).
std::string openClLibrary();

}  // namespace banet::opencl

#if BANET_OPENCL_DLOPEN && !defined(BANET_OPENCL_LOADER)
// Macros cannot be generated from the list above; a name left out here fails to link. The
// loader itself (BANET_OPENCL_LOADER) names the entry points without them.
#define clGetPlatformIDs (::banet::opencl::entryPoints().clGetPlatformIDs)
#define clGetPlatformInfo (::banet::opencl::entryPoints().clGetPlatformInfo)
#define clGetDeviceIDs (::banet::opencl::entryPoints().clGetDeviceIDs)
#define clGetDeviceInfo (::banet::opencl::entryPoints().clGetDeviceInfo)
#define clCreateContext (::banet::opencl::entryPoints().clCreateContext)
#define clReleaseContext (::banet::opencl::entryPoints().clReleaseContext)
#define clRetainContext (::banet::opencl::entryPoints().clRetainContext)
#define clGetContextInfo (::banet::opencl::entryPoints().clGetContextInfo)
#define clRetainCommandQueue (::banet::opencl::entryPoints().clRetainCommandQueue)
#define clGetCommandQueueInfo (::banet::opencl::entryPoints().clGetCommandQueueInfo)
#define clGetMemObjectInfo (::banet::opencl::entryPoints().clGetMemObjectInfo)
#define clGetImageInfo (::banet::opencl::entryPoints().clGetImageInfo)
#define clEnqueueBarrierWithWaitList (::banet::opencl::entryPoints().clEnqueueBarrierWithWaitList)
#define clEnqueueMarkerWithWaitList (::banet::opencl::entryPoints().clEnqueueMarkerWithWaitList)
#define clCreateCommandQueue (::banet::opencl::entryPoints().clCreateCommandQueue)
#define clReleaseCommandQueue (::banet::opencl::entryPoints().clReleaseCommandQueue)
#define clFinish (::banet::opencl::entryPoints().clFinish)
#define clCreateBuffer (::banet::opencl::entryPoints().clCreateBuffer)
#define clCreateSubBuffer (::banet::opencl::entryPoints().clCreateSubBuffer)
#define clCreateImage (::banet::opencl::entryPoints().clCreateImage)
#define clReleaseMemObject (::banet::opencl::entryPoints().clReleaseMemObject)
#define clCreateProgramWithSource (::banet::opencl::entryPoints().clCreateProgramWithSource)
#define clCreateProgramWithBinary (::banet::opencl::entryPoints().clCreateProgramWithBinary)
#define clBuildProgram (::banet::opencl::entryPoints().clBuildProgram)
#define clGetProgramInfo (::banet::opencl::entryPoints().clGetProgramInfo)
#define clGetProgramBuildInfo (::banet::opencl::entryPoints().clGetProgramBuildInfo)
#define clReleaseProgram (::banet::opencl::entryPoints().clReleaseProgram)
#define clCreateKernel (::banet::opencl::entryPoints().clCreateKernel)
#define clSetKernelArg (::banet::opencl::entryPoints().clSetKernelArg)
#define clGetKernelWorkGroupInfo (::banet::opencl::entryPoints().clGetKernelWorkGroupInfo)
#define clReleaseKernel (::banet::opencl::entryPoints().clReleaseKernel)
#define clEnqueueNDRangeKernel (::banet::opencl::entryPoints().clEnqueueNDRangeKernel)
#define clEnqueueReadBuffer (::banet::opencl::entryPoints().clEnqueueReadBuffer)
#define clEnqueueWriteBuffer (::banet::opencl::entryPoints().clEnqueueWriteBuffer)
#define clEnqueueReadBufferRect (::banet::opencl::entryPoints().clEnqueueReadBufferRect)
#define clEnqueueWriteBufferRect (::banet::opencl::entryPoints().clEnqueueWriteBufferRect)
#define clEnqueueFillBuffer (::banet::opencl::entryPoints().clEnqueueFillBuffer)
#define clEnqueueReadImage (::banet::opencl::entryPoints().clEnqueueReadImage)
#define clEnqueueWriteImage (::banet::opencl::entryPoints().clEnqueueWriteImage)
#define clEnqueueFillImage (::banet::opencl::entryPoints().clEnqueueFillImage)
#define clFlush (::banet::opencl::entryPoints().clFlush)
#define clWaitForEvents (::banet::opencl::entryPoints().clWaitForEvents)
#define clGetEventInfo (::banet::opencl::entryPoints().clGetEventInfo)
#define clGetEventProfilingInfo (::banet::opencl::entryPoints().clGetEventProfilingInfo)
#define clReleaseEvent (::banet::opencl::entryPoints().clReleaseEvent)
#endif
