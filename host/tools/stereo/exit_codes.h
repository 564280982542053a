// Exit codes of banet_stereo (docs/cli.md) and the error type that carries one.
#pragma once

#include <stdexcept>
#include <string>

#include "banet/banet.h"

namespace banet::stereo {

enum ExitCode {
  kExitOk = 0,
  kExitInternal = 1,  // a bug (BANET_INTERNAL, BANET_BUSY)
  kExitUsage = 2,     // bad command line
  kExitInput = 3,     // an image or list unreadable or unusable, an output not writable
  kExitModel = 4,     // the model file is missing, unreadable or not a BANet-2D model
  kExitDevice = 5,    // no matching OpenCL device, an OpenCL failure, out of memory, a
                      // configuration the device cannot run (fp16 without cl_khr_fp16)
};

// The exit code a failed API call maps to.
ExitCode exitCodeFor(banet_status status);

// A failure the tool reports in one line and exits with.
class ToolError : public std::runtime_error {
 public:
  ToolError(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// Throws ToolError for a failed status, with the API's message after `what`.
void check(banet_status status, const std::string& what);

// A tool's main: runs `body`, reports what it throws as "<tool>: error: ..." on stderr and
// returns its exit code (a ToolError's own; kExitInternal for OpenCV and other exceptions).
int runTool(const char* tool, int (*body)(int, char**), int argc, char** argv);

}  // namespace banet::stereo
