// Fuzz target: banet_stereo's image reader (readImage, host/tools/stereo/image_io.h) on
// arbitrary bytes. The decoding is OpenCV's and its codecs', which are not instrumented:
// ASan checks only their allocations and the libc calls it intercepts, and libFuzzer gets
// no coverage from inside them. So this checks that whatever they return or throw reaches
// the tool as the promised BGR8 picture or as a ToolError.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <opencv2/core/utils/logger.hpp>

#include "stereo/exit_codes.h"
#include "stereo/image_io.h"
#include "tests/fuzz/fuzz_input_file.h"

namespace {

// Without coverage inside the decoders every picture looks alike to libFuzzer, which would
// keep one seed for all formats. libFuzzer's extra counters give each (format, decoded or
// not, size class) a feature of its own instead.
constexpr int kFormats = 12, kOutcomes = 2, kSizeClasses = 8;
__attribute__((used, section("__libfuzzer_extra_counters")))
std::uint8_t outcome_counters[kFormats * kOutcomes * kSizeClasses];

// The format the first bytes announce, as OpenCV's readers tell them apart; 0: none.
int formatOf(const std::uint8_t* data, std::size_t size) {
  static const char* const kMagics[] = {
      "\x89PNG", "\xff\xd8", "II*", "MM", "RIFF", "BM", "Pf", "PF", "P", "#?", "\x76\x2f\x31\x01",
  };
  static_assert(sizeof(kMagics) / sizeof(kMagics[0]) < kFormats, "one class per magic and 0");
  for (std::size_t i = 0; i < sizeof(kMagics) / sizeof(kMagics[0]); ++i) {
    const std::size_t length = std::strlen(kMagics[i]);
    if (size >= length && std::memcmp(data, kMagics[i], length) == 0)
      return static_cast<int>(i) + 1;
  }
  return 0;
}

// 0 for nothing decoded, else the bit length of the larger side (1 px: 1), capped.
int sizeClassOf(const cv::Mat& image) {
  int side = image.empty() ? 0 : std::max(image.cols, image.rows), bits = 0;
  for (; side > 0 && bits < kSizeClasses - 1; side >>= 1) ++bits;
  return bits;
}

void count(int format, bool decoded, int size_class) {
  ++outcome_counters[(format * kOutcomes + (decoded ? 1 : 0)) * kSizeClasses + size_class];
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);  // one line per input
  cv::setNumThreads(0);  // one fuzzer per core: no worker threads per decode
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static banet::fuzz::InputFile file("image", ".img");
  const int format = formatOf(data, size);
  try {
    const cv::Mat image = banet::stereo::readImage(file.write(data, size));
    if (image.type() != CV_8UC3 || image.empty()) {
      std::fprintf(stderr, "fuzz_image: readImage returned a %dx%d %s, not a CV_8UC3 picture\n",
                   image.cols, image.rows, cv::typeToString(image.type()).c_str());
      std::abort();
    }
    count(format, true, sizeClassOf(image));
  } catch (const banet::stereo::ToolError&) {
    count(format, false, 0);
  }
  return 0;
}
