// Fuzz target: banet_stereo's PFM reader (readPfm, host/tools/stereo/pfm.h) on arbitrary
// bytes. A ToolError is the documented rejection; anything else (another exception, a
// sanitizer report, an allocation past libFuzzer's limit) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "stereo/exit_codes.h"
#include "stereo/pfm.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static banet::fuzz::InputFile file("pfm", ".pfm");
  try {
    const cv::Mat plane = banet::stereo::readPfm(file.write(data, size));
    // What the tool relies on: a one-channel float plane, never an empty one.
    if (plane.type() != CV_32FC1 || plane.empty()) {
      std::fprintf(stderr, "fuzz_pfm: readPfm returned a %dx%d %s, not a CV_32FC1 plane\n",
                   plane.cols, plane.rows, cv::typeToString(plane.type()).c_str());
      std::abort();
    }
  } catch (const banet::stereo::ToolError&) {
  }
  return 0;
}
