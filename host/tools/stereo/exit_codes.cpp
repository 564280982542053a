#include "stereo/exit_codes.h"

#include <cstdio>

#include <opencv2/core.hpp>

namespace banet::stereo {

ExitCode exitCodeFor(banet_status status) {
  switch (status) {
    case BANET_OK:
      return kExitOk;
    case BANET_INVALID_ARGUMENT:
      return kExitInput;
    case BANET_MODEL_FILE:
    case BANET_MODEL_FORMAT:
      return kExitModel;
    case BANET_DEVICE_NOT_FOUND:
    case BANET_OPENCL_ERROR:
    case BANET_OUT_OF_MEMORY:
    case BANET_UNSUPPORTED:
      return kExitDevice;
    case BANET_BUSY:
    case BANET_INTERNAL:
      break;
  }
  return kExitInternal;
}

void check(banet_status status, const std::string& what) {
  if (status == BANET_OK) return;
  const char* message = banet_last_error();
  std::string text = what + ": " + banet_status_name(status);
  if (message != nullptr && message[0] != '\0') text += ": " + std::string(message);
  throw ToolError(exitCodeFor(status), text);
}

int runTool(const char* tool, int (*body)(int, char**), int argc, char** argv) {
  try {
    return body(argc, argv);
  } catch (const ToolError& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return e.code();
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "%s: error: OpenCV: %s\n", tool, e.what());
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return kExitInternal;
  }
}

}  // namespace banet::stereo
