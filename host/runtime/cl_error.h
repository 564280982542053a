// Errors from OpenCL calls: the failing call, the CL error name and, for builds, the log.
#pragma once

#include "host/runtime/opencl.h"

#include <stdexcept>
#include <string>

namespace banet {

// Base of every error the library throws; the C API maps these to status codes.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A caller handed an op or a function something it cannot accept (shapes, nulls, ranges).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

// No OpenCL device matched the request.
class DeviceNotFound : public Error {
 public:
  using Error::Error;
};

// The device lacks a capability the requested configuration needs (the message names it,
// e.g. the cl_khr_fp16 extension for fp16 arithmetic).
class Unsupported : public Error {
 public:
  using Error::Error;
};

// A request does not fit the device's memory (checked before allocating where possible, or
// an allocation failed); the message gives the sizes (C API: BANET_OUT_OF_MEMORY).
class OutOfMemory : public Error {
 public:
  using Error::Error;
};

// The OpenCL C sources the library builds could not be had: a kernel override directory
// (BANET_KERNEL_DIR, RuntimeOptions::kernel_dir) that is missing or lacks a file. A set-up
// problem of the machine, not of the caller's arguments (C API: BANET_OPENCL_ERROR).
class KernelSourceError : public Error {
 public:
  using Error::Error;
};

class ClError : public Error {
 public:
  ClError(cl_int code, std::string call, std::string build_log = {});
  cl_int code() const { return code_; }
  const std::string& call() const { return call_; }
  const std::string& buildLog() const { return build_log_; }

 private:
  cl_int code_;
  std::string call_;
  std::string build_log_;
};

// "CL_OUT_OF_RESOURCES" for -5; "CL_UNKNOWN_ERROR(<n>)" for codes outside the 1.2 set.
std::string clErrorName(cl_int code);

namespace detail {
inline void checkCl(cl_int code, const char* call) {
  if (code != CL_SUCCESS) throw ClError(code, call);
}
}  // namespace detail

}  // namespace banet

// Checks an OpenCL call that returns cl_int; the thrown error names the call text.
#define BANET_CL_CHECK(call_expr) ::banet::detail::checkCl((call_expr), #call_expr)
