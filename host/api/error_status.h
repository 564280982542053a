// How the C API reports failures: every exception becomes a banet_status and a message in
// a thread-local buffer (banet_last_error), so no exception crosses the C boundary.
#pragma once

#include <string>

#include "banet/banet.h"

namespace banet::api {

// Stores `message` as this thread's last error and returns `status`.
banet_status fail(banet_status status, const std::string& message) noexcept;

// The status of the exception being handled (call only inside a catch block), with its
// message, prefixed by `function`, stored as this thread's last error.
banet_status failWithCurrentException(const char* function) noexcept;

const char* lastError() noexcept;

// Runs `body` (returning banet_status); any exception becomes its status and message.
template <typename Body>
banet_status guarded(const char* function, Body&& body) noexcept {
  try {
    return body();
  } catch (...) {
    return failWithCurrentException(function);
  }
}

}  // namespace banet::api
