// banet_eval: scores BANet-2D (public C API) and the OpenCV StereoSGBM baseline against
// ground-truth disparity over a list of pairs. Options, formats, metrics: docs/eval.md.
#include <cstdio>
#include <exception>
#include <string>

#include <opencv2/core.hpp>

#include "banet/banet.h"
#include "eval/eval_options.h"
#include "eval/eval_pairs.h"
#include "eval/evaluation.h"
#include "eval/report_json.h"
#include "eval/report_table.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"
#include "stereo/model_path.h"
#include "stereo/stereo_net.h"

namespace {

using namespace banet::eval;
using namespace banet::stereo;

int run(int argc, char** argv) {
  const EvalParseResult parsed = parseEvalArguments(argc, argv);
  const EvalOptions& o = parsed.options;
  if (o.help) {
    std::fputs(evalUsageText().c_str(), stdout);
    return kExitOk;
  }
  if (o.version) {
    std::printf("banet_eval %d.%d.%d (libbanet %s)\n", BANET_VERSION_MAJOR, BANET_VERSION_MINOR,
                BANET_VERSION_PATCH, banet_version());
    return kExitOk;
  }
  if (!parsed.error.empty()) {
    std::fprintf(stderr, "banet_eval: %s\n%s", parsed.error.c_str(),
                 argc <= 1 ? evalUsageText().c_str() : "try banet_eval --help\n");
    return kExitUsage;
  }
  // Inputs and output places first: a bad line fails before the model loads.
  const std::vector<EvalPair> pairs = pairsToEvaluate(o);
  if (!o.json.empty()) createParentFolders(o.json);
  if (!o.error_map.empty()) createParentFolders(o.error_map + "/x");

  RunInfo info;
  ModelChoice model{o.model, false};
  if (model.path.empty()) model = defaultModel(executablePath(argv[0]));
  if (model.untrained_fixture)
    std::fputs(untrainedFixtureWarning("banet_eval", model).c_str(), stderr);
  Options net_options;
  net_options.device = o.device;
  net_options.precision = o.precision;
  net_options.cache_dir = o.cache_dir;
  StereoNet net(model.path, net_options);
  info.model = model.path;
  info.untrained_fixture = model.untrained_fixture;
  info.device = net.deviceDescription();
  info.config = net.configDescription();
  info.network = net.networkName();
  if (!o.quiet) {
    std::fprintf(stderr, "banet_eval: model %s on %s, %zu pair(s)\n", model.path.c_str(),
                 info.device.c_str(), pairs.size());
    std::fprintf(stderr, "banet_eval: config: %s\n", info.config.c_str());
  }
  printCacheReport("banet_eval", net, o.cache_dir, o.quiet);

  Progress progress(static_cast<int>(pairs.size()), Progress::styleFor(stderr, o.quiet));
  const EvalRun result = evaluate(o, pairs, net, info, progress);
  std::fputs(formatTable(result, o.per_pair).c_str(), stdout);
  if (!o.json.empty()) writeJson(o.json, reportJson(result, o));
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return banet::stereo::runTool("banet_eval", run, argc, argv);
}
