// eval_check: inputs and checks for the banet_eval CLI tests (tests/eval/CMakeLists.txt).
//   eval_check fixture-gt FIXTURE.safetensors OUT       the fixture's disparity: OUT.pfm
//       float, OUT.png KITTI 16-bit
//   eval_check shifted DIR NAME WIDTH HEIGHT SHIFT      DIR/NAME_{left,right}.png: random
//       texture, right = left shifted by SHIFT px; DIR/NAME_gt4.png: 8-bit, value 4*SHIFT
//       (Middlebury's "x 4"), 0 (unknown) where x < SHIFT
//   eval_check json REPORT.json [sgbm|no-sgbm]         every field banet_eval writes
//   eval_check json-range REPORT.json POINTER MIN MAX   MIN <= value <= MAX (JSON pointer)
//   eval_check json-equals REPORT.json POINTER VALUE    value == VALUE (JSON text: true, 3)
// Prints what it checked; exit 0 when the check holds, 1 otherwise.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "host/model/safetensors.h"
#include "stereo/image_io.h"
#include "stereo/options.h"
#include "stereo/pfm.h"

namespace {

using nlohmann::json;

int fail(const std::string& message) {
  std::fprintf(stderr, "eval_check: FAIL: %s\n", message.c_str());
  return 1;
}

int fixtureGt(const std::string& fixture, const std::string& out) {
  const auto st = banet::model::SafeTensors::fromFile(fixture);
  const auto& shape = st.entry("disp").shape;
  const int h = static_cast<int>(shape[2]), w = static_cast<int>(shape[3]);
  const std::vector<float> disp = st.floats("disp");
  cv::Mat plane(h, w, CV_32FC1);
  std::copy(disp.begin(), disp.end(), plane.ptr<float>());
  if (banet::stereo::disparityFormatOf(out) == banet::stereo::DisparityFormat::kPfm)
    banet::stereo::writePfm(out, plane);
  else if (!cv::imwrite(out, banet::stereo::kittiDisparity(plane)))
    return fail("cannot write " + out);
  std::printf("%s: the %dx%d disparity of %s\n", out.c_str(), w, h, fixture.c_str());
  return 0;
}

int shifted(const std::string& dir, const std::string& name, int w, int h, int shift) {
  std::filesystem::create_directories(dir);
  cv::Mat left(h, w, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(left, cv::RNG::UNIFORM, 0, 256);
  cv::Mat right(h, w, CV_8UC3);
  for (int x = 0; x < w; ++x) left.col(std::min(x + shift, w - 1)).copyTo(right.col(x));
  cv::Mat gt(h, w, CV_8UC1, cv::Scalar(4 * shift));
  gt(cv::Rect(0, 0, shift, h)).setTo(0);
  const std::string base = dir + "/" + name;
  if (!cv::imwrite(base + "_left.png", left) || !cv::imwrite(base + "_right.png", right) ||
      !cv::imwrite(base + "_gt4.png", gt))
    return fail("cannot write " + base + "_*.png");
  std::printf("%s_{left,right,gt4}.png: %dx%d shifted by %d px\n", base.c_str(), w, h, shift);
  return 0;
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return json::parse(in);
}

int checkFields(const std::string& path, bool sgbm) {
  const json j = readJson(path);
  const std::vector<std::string> metric = {"/valid_pixels", "/epe",  "/bad1",
                                           "/bad2",         "/bad3", "/d1"};
  std::vector<std::string> need = {"/tool",
                                   "/version",
                                   "/options/list",
                                   "/options/scale",
                                   "/options/gt_format",
                                   "/options/gt_scale",
                                   "/options/sgbm",
                                   "/options/device",
                                   "/options/precision",
                                   "/model/path",
                                   "/model/untrained_fixture",
                                   "/device",
                                   "/config",
                                   "/metrics/d1",
                                   "/totals/pairs",
                                   "/totals/banet/mean_ms"};
  for (const char* total : {"/totals/banet/pixel_weighted", "/totals/banet/mean_of_pairs"})
    for (const auto& m : metric) need.push_back(total + m);
  if (j.at("pairs").empty()) return fail(path + ": no pairs");
  for (size_t i = 0; i < j.at("pairs").size(); ++i) {
    const std::string p = "/pairs/" + std::to_string(i);
    for (const char* f : {"/left", "/right", "/gt", "/line", "/stem", "/width", "/height",
                          "/gt_format", "/banet/ms"})
      need.push_back(p + f);
    for (const auto& m : metric) need.push_back(p + "/banet" + m);
    if (sgbm) {
      need.push_back(p + "/sgbm/density");
      need.push_back(p + "/sgbm_trials/0/score/epe");
      need.push_back(p + "/sgbm_trials/0/chosen");
      for (const auto& m : metric) need.push_back(p + "/sgbm" + m);
    }
  }
  if (sgbm)
    for (const char* f :
         {"/sgbm_parameters/numDisparities", "/sgbm_parameters/blockSize", "/sgbm_parameters/P1",
          "/sgbm_parameters/P2", "/sgbm_parameters/mode", "/sgbm_parameters/uniquenessRatio",
          "/sgbm_parameters/fill", "/totals/sgbm/pixel_weighted/d1",
          "/totals/sgbm/mean_of_pairs/epe", "/totals/sgbm/mean_density"})
      need.push_back(f);
  for (const auto& pointer : need)
    if (!j.contains(json::json_pointer(pointer))) return fail(path + " lacks " + pointer);
  if (!sgbm) {
    for (const char* f : {"/sgbm_parameters", "/totals/sgbm", "/pairs/0/sgbm"})
      if (!j.at(json::json_pointer(f)).is_null()) return fail(path + ": " + f + " is not null");
  }
  std::printf("%s has all %zu fields%s\n", path.c_str(), need.size(),
              sgbm ? "" : ", SGBM fields null");
  return 0;
}

int jsonRange(const std::string& path, const std::string& pointer, double lo, double hi) {
  const json j = readJson(path);
  const json& v = j.at(json::json_pointer(pointer));
  if (!v.is_number()) return fail(path + ": " + pointer + " is " + v.dump());
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    return fail(path + ": " + pointer + " = " + std::to_string(x) + ", not in [" +
                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  std::printf("%s: %s = %g in [%g, %g]\n", path.c_str(), pointer.c_str(), x, lo, hi);
  return 0;
}

int jsonEquals(const std::string& path, const std::string& pointer, const std::string& text) {
  const json j = readJson(path);
  const json& v = j.at(json::json_pointer(pointer));
  if (v != json::parse(text))
    return fail(path + ": " + pointer + " is " + v.dump() + ", not " + text);
  std::printf("%s: %s = %s\n", path.c_str(), pointer.c_str(), v.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 3 && a[0] == "fixture-gt") return fixtureGt(a[1], a[2]);
    if (a.size() == 6 && a[0] == "shifted")
      return shifted(a[1], a[2], std::atoi(a[3].c_str()), std::atoi(a[4].c_str()),
                     std::atoi(a[5].c_str()));
    if ((a.size() == 2 || a.size() == 3) && a[0] == "json")
      return checkFields(a[1], a.size() == 2 || a[2] != "no-sgbm");
    if (a.size() == 5 && a[0] == "json-range")
      return jsonRange(a[1], a[2], std::atof(a[3].c_str()), std::atof(a[4].c_str()));
    if (a.size() == 4 && a[0] == "json-equals") return jsonEquals(a[1], a[2], a[3]);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::fprintf(stderr, "usage: see the comment at the top of tests/eval/eval_check.cpp\n");
  return 2;
}
