#include "host/api/error_status.h"

#include <new>

#include "host/model/model_error.h"
#include "host/runtime/cl_error.h"

namespace banet::api {
namespace {

thread_local std::string t_last_error;
// Set when the message itself could not be stored (no memory left for it).
thread_local bool t_message_lost = false;

// Device allocations report CL_MEM_OBJECT_ALLOCATION_FAILURE (also from the launch that
// first touches a lazily allocated buffer) or CL_OUT_OF_HOST_MEMORY; CL_OUT_OF_RESOURCES
// means memory only from clCreateBuffer (elsewhere it can be a kernel's register needs).
bool isAllocationFailure(const ClError& e) {
  switch (e.code()) {
    case CL_MEM_OBJECT_ALLOCATION_FAILURE:
    case CL_OUT_OF_HOST_MEMORY:
      return true;
    case CL_OUT_OF_RESOURCES:
      return e.call().rfind("clCreateBuffer", 0) == 0;
    default:
      return false;
  }
}

}  // namespace

banet_status fail(banet_status status, const std::string& message) noexcept {
  try {
    t_last_error = message;
    t_message_lost = false;
  } catch (...) {
    t_message_lost = true;
  }
  return status;
}

banet_status failWithCurrentException(const char* function) noexcept {
  banet_status status = BANET_INTERNAL;
  const char* what = "unknown exception";
  try {
    throw;
  } catch (const InvalidArgument& e) {
    status = BANET_INVALID_ARGUMENT;
    what = e.what();
  } catch (const ModelFileError& e) {
    status = BANET_MODEL_FILE;
    what = e.what();
  } catch (const ModelFormatError& e) {
    status = BANET_MODEL_FORMAT;
    what = e.what();
  } catch (const DeviceNotFound& e) {
    status = BANET_DEVICE_NOT_FOUND;
    what = e.what();
  } catch (const Unsupported& e) {
    status = BANET_UNSUPPORTED;
    what = e.what();
  } catch (const ClError& e) {
    status = isAllocationFailure(e) ? BANET_OUT_OF_MEMORY : BANET_OPENCL_ERROR;
    what = e.what();
  } catch (const OutOfMemory& e) {
    status = BANET_OUT_OF_MEMORY;
    what = e.what();
  } catch (const KernelSourceError& e) {
    status = BANET_OPENCL_ERROR;
    what = e.what();
  } catch (const std::bad_alloc&) {
    status = BANET_OUT_OF_MEMORY;
    what = "host memory allocation failed";
  } catch (const std::exception& e) {
    status = BANET_INTERNAL;
    what = e.what();
  } catch (...) {
    status = BANET_INTERNAL;
  }
  try {
    return fail(status, std::string(function) + ": " + what);
  } catch (...) {
    t_message_lost = true;
    return status;
  }
}

const char* lastError() noexcept {
  return t_message_lost ? "(the error message could not be stored: out of memory)"
                        : t_last_error.c_str();
}

}  // namespace banet::api
