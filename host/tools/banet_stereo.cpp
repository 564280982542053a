// banet_stereo: disparity (and colour, attention, confidence, depth pictures) of rectified
// stereo pairs with BANet-2D or BANet-3D, through the public C API only. Options, exit codes and
// file formats: docs/cli.md.
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "banet/banet.h"
#include "stereo/colormap.h"
#include "stereo/depth.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"
#include "stereo/model_path.h"
#include "stereo/options.h"
#include "stereo/pair_list.h"
#include "stereo/pfm.h"
#include "stereo/stereo_net.h"

namespace {

using namespace banet::stereo;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void writeDisparity(const std::string& path, const cv::Mat& disparity) {
  if (disparityFormatOf(path) == DisparityFormat::kPfm)
    writePfm(path, disparity);
  else
    writeImage(path, kittiDisparity(disparity));
}

// "641x555, disparity 0.3 .. 121.7 px, 1520 ms"
std::string summary(const cv::Mat& disparity, double ms) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(disparity, &lo, &hi);
  char text[128];
  std::snprintf(text, sizeof text, "%dx%d, disparity %.1f .. %.1f px, %.0f ms", disparity.cols,
                disparity.rows, lo, hi, ms);
  return text;
}

std::string resolveModel(const Options& o, const char* argv0) {
  if (!o.model.empty()) return o.model;
  const ModelChoice choice = defaultModel(executablePath(argv0));
  if (choice.untrained_fixture)
    std::fputs(untrainedFixtureWarning("banet_stereo", choice).c_str(), stderr);
  return choice.path;
}

void runSingle(const Options& o, StereoNet& net) {
  const auto start = Clock::now();
  const StereoPair pair = loadPair(o.left, o.right, o.scale);
  const StereoResult result = net.compute(pair, !o.confidence.empty(), !o.attention.empty());
  if (!o.output.empty()) writeDisparity(o.output, result.disparity);
  if (!o.color.empty()) {
    const ColorRange range = o.color_range ? *o.color_range : autoRange(result.disparity);
    writeImage(o.color, withLegend(colorize(result.disparity, range), range, "disparity, px"));
  }
  if (!o.attention.empty()) writeImage(o.attention, unitToGray8(result.attention));
  if (!o.confidence.empty()) writeImage(o.confidence, unitToGray8(result.confidence));
  if (!o.depth.empty())
    // --focal is in pixels of the images as given; the disparity is at the scaled size.
    writePfm(o.depth, depthFromDisparity(result.disparity, *o.focal * o.scale, *o.baseline));
  if (!o.quiet)
    std::fprintf(stderr, "banet_stereo: %s: %s\n", o.left.c_str(),
                 summary(result.disparity, msSince(start)).c_str());
  if (o.timings) std::fprintf(stderr, "banet_stereo: timings: %s\n", net.lastTimings().c_str());
}

// "2.4 frames/s, 12 s left" after `done` of `total` pairs in `seconds`.
std::string rate(int done, int total, double seconds) {
  char text[96];
  const double fps = seconds > 0 ? done / seconds : 0;
  if (done < total && fps > 0)
    std::snprintf(text, sizeof text, "%.2f frames/s, %.0f s left", fps, (total - done) / fps);
  else
    std::snprintf(text, sizeof text, "%.2f frames/s", fps);
  return text;
}

// A frame of the list in flight: its job and the planes banet_wait fills.
struct PendingPair {
  int index = 0;
  Clock::time_point start;
  StereoResult result;
};

// Runs every line through asynchronous frames, so reading the next pair's files and
// writing the last one's overlap the network; a pair whose files fail is reported and
// skipped, any other failure (model, device) stops the run. Returns the exit code of the
// first failure.
int runList(const Options& o, StereoNet& net, const std::vector<PairJob>& jobs) {
  int first_failure = kExitOk;
  int done = 0;
  const int n = static_cast<int>(jobs.size());
  const auto run_start = Clock::now();
  std::deque<PendingPair> pending;
  auto fail = [&](int i, const ToolError& e) {
    std::fprintf(stderr, "[%d/%d] line %d: error: %s\n", i + 1, n, jobs[i].line, e.what());
    if (first_failure == kExitOk) first_failure = e.code();
    return e.code() != kExitInput;  // stop
  };
  // Waits for the oldest frame and writes its file; false when the run must stop.
  auto finishOldest = [&] {
    PendingPair p = std::move(pending.front());
    pending.pop_front();
    const PairJob& job = jobs[p.index];
    try {
      net.wait();
      writeDisparity(job.output, p.result.disparity);
      ++done;
      if (!o.quiet)
        std::fprintf(stderr, "[%d/%d] %s -> %s: %s; %s\n", p.index + 1, n, job.left.c_str(),
                     job.output.c_str(), summary(p.result.disparity, msSince(p.start)).c_str(),
                     rate(done, n, msSince(run_start) / 1000).c_str());
      if (o.timings)
        std::fprintf(stderr, "[%d/%d] timings: %s\n", p.index + 1, n, net.lastTimings().c_str());
    } catch (const ToolError& e) {
      return !fail(p.index, e);
    }
    return true;
  };
  bool stop = false;
  for (int i = 0; i < n && !stop; ++i) {
    PendingPair p;
    p.index = i;
    p.start = Clock::now();
    try {
      const StereoPair pair = loadPair(jobs[i].left, jobs[i].right, o.scale);
      if (static_cast<int>(pending.size()) == StereoNet::framesInFlight() && !finishOldest()) {
        stop = true;
        break;
      }
      p.result = net.submit(pair);
      pending.push_back(std::move(p));
    } catch (const ToolError& e) {
      stop = fail(i, e);
    }
  }
  // What is in flight still gets written (a stop came from a file or device failure).
  while (!pending.empty())
    if (!finishOldest()) stop = true;
  std::fprintf(stderr, "banet_stereo: %d of %d pairs done in %.1f s (%s)\n", done, n,
               msSince(run_start) / 1000, rate(done, done, msSince(run_start) / 1000).c_str());
  return first_failure;
}

int run(int argc, char** argv) {
  const ParseResult parsed = parseArguments(argc, argv);
  const Options& o = parsed.options;
  if (o.help) {
    std::fputs(usageText().c_str(), stdout);
    return kExitOk;
  }
  if (o.version) {
    std::printf("banet_stereo %d.%d.%d (libbanet %s)\n", BANET_VERSION_MAJOR, BANET_VERSION_MINOR,
                BANET_VERSION_PATCH, banet_version());
    return kExitOk;
  }
  if (!parsed.error.empty()) {
    std::fprintf(stderr, "banet_stereo: %s\n%s", parsed.error.c_str(),
                 argc <= 1 ? usageText().c_str() : "try banet_stereo --help\n");
    return kExitUsage;
  }
  // The list and the output folders come first: a bad line or an unwritable place fails
  // before the model loads and the kernels build.
  const std::vector<PairJob> jobs = o.list.empty() ? std::vector<PairJob>{} : readPairList(o.list);
  for (const std::string* path : {&o.output, &o.color, &o.attention, &o.confidence, &o.depth})
    if (!path->empty()) createParentFolders(*path);
  const std::string model = resolveModel(o, argv[0]);
  StereoNet net(model, o);
  if (!o.quiet) {
    std::fprintf(stderr, "banet_stereo: model %s on %s\n", model.c_str(),
                 net.deviceDescription().c_str());
    std::fprintf(stderr, "banet_stereo: config: %s\n", net.configDescription().c_str());
    std::fprintf(stderr, "banet_stereo: network: %s\n", net.modelDescription().c_str());
  }
  printCacheReport("banet_stereo", net, o.cache_dir, o.quiet);
  if (!jobs.empty()) return runList(o, net, jobs);
  runSingle(o, net);
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return banet::stereo::runTool("banet_stereo", run, argc, argv);
}
