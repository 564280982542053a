#include "eval/report_json.h"

#include <cmath>
#include <fstream>
#include <optional>

#include <opencv2/core/version.hpp>

#include "banet/banet.h"
#include "stereo/atomic_file.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"

namespace banet::eval {
namespace {

using nlohmann::json;

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json metricsJson(const Metrics& m) {
  return {{"valid_pixels", m.valid}, {"epe", number(m.epe)},   {"bad1", number(m.bad1)},
          {"bad2", number(m.bad2)},  {"bad3", number(m.bad3)}, {"d1", number(m.d1)}};
}

json scoreJson(const MethodScore& s, bool with_density) {
  json j = metricsJson(s.metrics);
  j["ms"] = s.milliseconds;
  if (with_density) j["density"] = s.density;
  return j;
}

json totalsJson(const MethodTotals& t, bool with_density) {
  json j = {{"pixel_weighted", metricsJson(t.pixel_weighted)},
            {"mean_of_pairs", metricsJson(t.mean_of_pairs)},
            {"mean_ms", t.mean_milliseconds}};
  if (with_density) j["mean_density"] = t.mean_density;
  return j;
}

json deviceSpecJson(const stereo::DeviceSpec& d) {
  switch (d.kind) {
    case BANET_DEVICE_CPU:
      return "cpu";
    case BANET_DEVICE_GPU:
      return "gpu";
    case BANET_DEVICE_EXPLICIT:
      return std::to_string(d.platform) + ":" + std::to_string(d.device);
    default:
      return "auto";
  }
}

json configurationJson(const SgbmParameters& p) {
  return {{"numDisparities", p.num_disparities},
          {"blockSize", p.block_size},
          {"P1", p.p1},
          {"P2", p.p2},
          {"mode", std::string("MODE_") + sgbmModeName(p.mode)},
          {"colour_input", p.colour_input}};
}

json trialsJson(const PairScore& p) {
  json trials = json::array();
  for (size_t i = 0; i < p.sgbm_trials.size(); ++i) {
    json j = configurationJson(p.sgbm_trials[i].parameters);
    j["score"] = scoreJson(p.sgbm_trials[i].score, true);
    j["chosen"] = static_cast<int>(i) == p.sgbm_chosen;
    trials.push_back(std::move(j));
  }
  return trials;
}

json candidatesJson(const EvalRun& run) {
  json candidates = json::array();
  for (size_t i = 0; i < run.sgbm_candidates.size(); ++i) {
    const SgbmCandidateTotals& c = run.sgbm_candidates[i];
    candidates.push_back({{"configuration", c.label},
                          {"pixel_weighted", metricsJson(c.pixel_weighted)},
                          {"mean_density", c.mean_density},
                          {"pairs_chosen", c.pairs_won},
                          {"lowest_epe_overall", static_cast<int>(i) == run.sgbm_best_overall}});
  }
  return candidates;
}

json attentionJson(const std::optional<AttentionHistogram>& h) {
  if (!h) return nullptr;
  json bins = json::array();
  for (int b = 0; b < AttentionHistogram::kBins; ++b) bins.push_back(h->share(b));
  return {{"pixels", h->pixels()},
          {"nan_pixels", h->nans()},
          {"mean", h->mean()},
          {"percent_below_0.1", h->shareBelow(0.1)},
          {"percent_above_0.9", h->shareAbove(0.9)},
          {"percent_per_bin", bins}};
}

json sgbmJson(const SgbmParameters& p, SgbmChoice choice) {
  return {{"implementation", std::string("OpenCV ") + CV_VERSION + " cv::StereoSGBM"},
          {"selection",
           choice == SgbmChoice::kAuto
               ? "auto: per pair, the lowest-EPE of blocks 3/5/7 x MODE_SGBM/MODE_HH (each "
                 "pair's sgbm_trials); the parameters below are the last pair's choice"
               : "fixed: one configuration"},
          {"input", p.colour_input ? "colour (BGR) of the evaluated pair"
                                   : "grey (cv::COLOR_BGR2GRAY) of the evaluated pair"},
          {"minDisparity", p.min_disparity},
          {"numDisparities", p.num_disparities},
          {"blockSize", p.block_size},
          {"P1", p.p1},
          {"P2", p.p2},
          {"disp12MaxDiff", p.disp12_max_diff},
          {"preFilterCap", p.pre_filter_cap},
          {"uniquenessRatio", p.uniqueness_ratio},
          {"speckleWindowSize", p.speckle_window_size},
          {"speckleRange", p.speckle_range},
          {"mode", std::string("MODE_") + sgbmModeName(p.mode)},
          {"output", "fixed point / 16; negative = invalid"},
          {"fill",
           "KITTI devkit interpolateBackground: an inner row gap takes the smaller of its "
           "two valid neighbours, a border gap its one neighbour; empty rows take the "
           "nearest valid row"}};
}

}  // namespace

json reportJson(const EvalRun& run, const EvalOptions& o) {
  json options = {{"list", o.list},
                  {"left", o.left},
                  {"right", o.right},
                  {"gt", o.gt},
                  {"gt_format", gtFormatName(o.gt_format)},
                  {"gt_scale", o.gt_scale},
                  {"scale", o.scale},
                  {"model", o.model},
                  {"device", deviceSpecJson(o.device)},
                  {"precision", banet_precision_name(o.precision)},
                  {"sgbm", o.sgbm},
                  {"sgbm_choice", sgbmChoiceName(o.sgbm_choice)},
                  {"sgbm_disparities", o.sgbm_disparities},
                  {"max_disp", o.max_disparity},
                  {"per_pair", o.per_pair},
                  {"attention", o.attention},
                  {"json", o.json},
                  {"error_map", o.error_map}};
  json pairs = json::array();
  for (const PairScore& p : run.pairs) {
    json j = {{"left", p.pair.left},
              {"right", p.pair.right},
              {"gt", p.pair.gt},
              {"line", p.pair.line},
              {"stem", p.stem},
              {"width", p.size.width},
              {"height", p.size.height},
              {"gt_format", gtFormatName(p.gt_format)},
              {"banet", scoreJson(p.banet, false)},
              {"sgbm", p.sgbm ? scoreJson(*p.sgbm, true) : json(nullptr)},
              {"sgbm_trials", p.sgbm ? trialsJson(p) : json(nullptr)},
              {"attention", attentionJson(p.attention)}};
    pairs.push_back(std::move(j));
  }
  return {{"tool", "banet_eval"},
          {"version", banet_version()},
          {"options", options},
          {"model", {{"path", run.info.model}, {"untrained_fixture", run.info.untrained_fixture}}},
          {"device", run.info.device},
          {"network", run.info.network},
          {"config", run.info.config},
          {"metrics",
           {{"error", "|d - gt| px over pixels with known gt (finite, > 0)"},
            {"epe", "mean error, px"},
            {"bad1", "% error > 1 px"},
            {"bad2", "% error > 2 px"},
            {"bad3", "% error > 3 px"},
            {"d1", "% error > 3 px and > 5 % of gt"},
            {"pixel_weighted", "over all known pixels of all pairs"},
            {"mean_of_pairs", "mean of the per-pair values (pairs with known pixels)"},
            {"attention",
             "--attention: the attention map A over every pixel of the pair: "
             "percent_per_bin over [0, 0.1), [0.1, 0.2), ..., [0.9, 1]"}}},
          {"sgbm_parameters", o.sgbm ? sgbmJson(run.info.sgbm, o.sgbm_choice) : json(nullptr)},
          {"pairs", pairs},
          {"totals",
           {{"pairs", run.pairs.size()},
            {"banet", totalsJson(run.banet, false)},
            {"sgbm", run.sgbm ? totalsJson(*run.sgbm, true) : json(nullptr)},
            {"attention", attentionJson(run.attention)},
            {"sgbm_configurations",
             run.sgbm_candidates.empty() ? json(nullptr) : candidatesJson(run)}}}};
}

void writeJson(const std::string& path, const json& report) {
  stereo::createParentFolders(path);
  stereo::writeAtomically(path, [&](const std::string& file) {
    std::ofstream out(file);
    if (!out) throw stereo::ToolError(stereo::kExitInput, path + ": cannot open for writing");
    out << report.dump(2) << '\n';
    out.close();
    if (!out) throw stereo::ToolError(stereo::kExitInput, path + ": write failed (disk full?)");
  });
}

}  // namespace banet::eval
