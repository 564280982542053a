// cli_check: the checks the CLI tests run on banet_stereo's files, reading them with
// OpenCV (independently of the tool's writers), plus the export of the fixture pairs.
//   cli_check export FIXTURE.safetensors DIR NAME   DIR/NAME_{left,right}.{png,ppm}
//   cli_check bad-inputs DIR                        tiny.png, not_an_image.png, narrow.png
//   cli_check golden FIXTURE.safetensors DISP.pfm TOL  |disp - fixture disp| <= TOL px
//   cli_check kitti DISP.pfm DISP.png               png / 256 = pfm within 1/512 px
//   cli_check depth DISP.pfm DEPTH.pfm FOCAL BASELINE  depth = f*B/d, +inf where d <= 0
//   cli_check size IMAGE WIDTH HEIGHT CHANNELS DEPTH   (DEPTH: 8u, 16u or 32f)
//   cli_check color COLOR.png WIDTH HEIGHT          a picture with a legend column
//   cli_check centre FIXTURE.safetensors            prints the centre pixel's disparity
// Prints what it checked; exit 0 when the check holds, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "host/model/safetensors.h"
#include "stereo/pfm.h"

namespace {

using banet::model::SafeTensors;

int fail(const std::string& message) {
  std::fprintf(stderr, "cli_check: FAIL: %s\n", message.c_str());
  return 1;
}

// A float32 plane read by OpenCV's own PFM decoder, cross-checked with the tool's reader.
cv::Mat readFloatPlane(const std::string& path) {
  const cv::Mat plane = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (plane.empty() || plane.type() != CV_32FC1)
    throw std::runtime_error(path + ": OpenCV does not read it as a one-channel float image");
  const cv::Mat ours = banet::stereo::readPfm(path);
  if (ours.size() != plane.size())
    throw std::runtime_error(path + ": the tool's PFM reader and OpenCV's disagree on the size");
  for (int y = 0; y < plane.rows; ++y)
    for (int x = 0; x < plane.cols; ++x) {
      const float a = plane.at<float>(y, x), b = ours.at<float>(y, x);
      if (!(a == b || (std::isnan(a) && std::isnan(b))))
        throw std::runtime_error(path + ": OpenCV and the tool's reader differ at (" +
                                 std::to_string(x) + ", " + std::to_string(y) + ")");
    }
  return plane;
}

// A [1, 3, H, W] float tensor with values 0..255 as a BGR8 image.
cv::Mat imageOf(const SafeTensors& st, const std::string& name) {
  const auto& shape = st.entry(name).shape;
  const int h = static_cast<int>(shape[2]), w = static_cast<int>(shape[3]);
  const std::vector<float> v = st.floats(name);
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        bgr.at<cv::Vec3b>(y, x)[2 - c] =
            cv::saturate_cast<uchar>(v[(static_cast<size_t>(c) * h + y) * w + x]);
  return bgr;
}

int exportPair(const std::string& fixture, const std::string& dir, const std::string& name) {
  const SafeTensors st = SafeTensors::fromFile(fixture);
  std::filesystem::create_directories(dir);
  for (const char* side : {"left", "right"}) {
    const cv::Mat image = imageOf(st, side);
    for (const char* ext : {".png", ".ppm"}) {
      const std::string path = dir + "/" + name + "_" + side + ext;
      if (!cv::imwrite(path, image)) return fail("cannot write " + path);
    }
  }
  std::printf("exported %s pair of %s\n", name.c_str(), fixture.c_str());
  return 0;
}

int badInputs(const std::string& dir) {
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/tiny.png", cv::Mat(16, 16, CV_8UC3, cv::Scalar(90, 120, 200)));
  cv::imwrite(dir + "/narrow.png", cv::Mat(64, 95, CV_8UC3, cv::Scalar(90, 120, 200)));
  std::ofstream(dir + "/not_an_image.png") << "this is text, not a PNG\n";
  std::printf("bad inputs in %s\n", dir.c_str());
  return 0;
}

int golden(const std::string& fixture, const std::string& pfm, double tol) {
  const SafeTensors st = SafeTensors::fromFile(fixture);
  const auto& shape = st.entry("disp").shape;
  const int h = static_cast<int>(shape[2]), w = static_cast<int>(shape[3]);
  const std::vector<float> want = st.floats("disp");
  const cv::Mat got = readFloatPlane(pfm);
  if (got.cols != w || got.rows != h)
    return fail(pfm + " is " + std::to_string(got.cols) + "x" + std::to_string(got.rows) +
                ", the fixture " + std::to_string(w) + "x" + std::to_string(h));
  double worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double e = std::abs(got.at<float>(y, x) - want[static_cast<size_t>(y) * w + x]);
      if (!(e <= tol))
        return fail(pfm + ": (" + std::to_string(x) + ", " + std::to_string(y) + ") is " +
                    std::to_string(got.at<float>(y, x)) + " px, fixture " +
                    std::to_string(want[static_cast<size_t>(y) * w + x]));
      worst = std::max(worst, e);
    }
  std::printf("%s matches the fixture disparity: max error %.3g px (limit %g)\n", pfm.c_str(),
              worst, tol);
  return 0;
}

int kitti(const std::string& pfm, const std::string& png) {
  const cv::Mat d = readFloatPlane(pfm);
  const cv::Mat k = cv::imread(png, cv::IMREAD_UNCHANGED);
  if (k.type() != CV_16UC1 || k.size() != d.size())
    return fail(png + " is not a 16-bit grey PNG of the PFM's size");
  int valid = 0;
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      const int p = k.at<std::uint16_t>(y, x);
      // KITTI: 0 = no disparity; otherwise round(d * 256) (saturated at 65535).
      const bool ok = v <= 0.f ? p == 0 : std::abs(p / 256.0 - v) <= 0.5 / 256 + 1e-6 || p == 65535;
      if (!ok)
        return fail(png + ": (" + std::to_string(x) + ", " + std::to_string(y) + ") is " +
                    std::to_string(p) + "/256, PFM " + std::to_string(v));
      valid += p != 0;
    }
  if (valid == 0) return fail(png + " has no valid disparity at all");
  std::printf("%s = %s x 256 within rounding (%d valid pixels)\n", png.c_str(), pfm.c_str(), valid);
  return 0;
}

int depth(const std::string& pfm, const std::string& depth_pfm, double f, double b) {
  const cv::Mat d = readFloatPlane(pfm);
  const cv::Mat z = readFloatPlane(depth_pfm);
  if (z.size() != d.size()) return fail(depth_pfm + " differs in size from " + pfm);
  for (int y = 0; y < d.rows; ++y)
    for (int x = 0; x < d.cols; ++x) {
      const double v = d.at<float>(y, x), got = z.at<float>(y, x);
      const bool ok =
          v > 0 ? std::abs(got - f * b / v) <= 1e-6 * f * b / v : std::isinf(got) && got > 0;
      if (!ok)
        return fail(depth_pfm + ": (" + std::to_string(x) + ", " + std::to_string(y) + ") is " +
                    std::to_string(got) + " for disparity " + std::to_string(v));
    }
  std::printf("%s = %g * %g / disparity\n", depth_pfm.c_str(), f, b);
  return 0;
}

int size(const std::string& path, int w, int h, int channels, const std::string& depth) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) return fail(path + ": unreadable");
  const int want_depth = depth == "8u" ? CV_8U : depth == "16u" ? CV_16U : CV_32F;
  if (m.cols != w || m.rows != h || m.channels() != channels || m.depth() != want_depth)
    return fail(path + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + "x" +
                std::to_string(m.channels()) + " depth " + std::to_string(m.depth()));
  std::printf("%s: %dx%d, %d channel(s), %s\n", path.c_str(), w, h, channels, depth.c_str());
  return 0;
}

int color(const std::string& path, int w, int h) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty() || m.type() != CV_8UC3) return fail(path + ": not an 8-bit colour picture");
  if (m.cols <= w || m.rows < h) return fail(path + " has no room for a legend");
  // The disparity part is coloured (not grey) and not one flat colour.
  cv::Scalar mean, stddev;
  cv::meanStdDev(m(cv::Rect(0, 0, w, h)), mean, stddev);
  if (stddev[0] + stddev[1] + stddev[2] < 1.0) return fail(path + ": the map is one flat colour");
  std::printf("%s: %dx%d picture with a %d px legend column\n", path.c_str(), m.cols, m.rows,
              m.cols - w);
  return 0;
}

int centre(const std::string& fixture) {
  const SafeTensors st = SafeTensors::fromFile(fixture);
  const auto& shape = st.entry("disp").shape;
  const int h = static_cast<int>(shape[2]), w = static_cast<int>(shape[3]);
  std::printf("%.6f\n", st.floats("disp")[static_cast<size_t>(h / 2) * w + w / 2]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 4 && a[0] == "export") return exportPair(a[1], a[2], a[3]);
    if (a.size() == 2 && a[0] == "centre") return centre(a[1]);
    if (a.size() == 2 && a[0] == "bad-inputs") return badInputs(a[1]);
    if (a.size() == 4 && a[0] == "golden") return golden(a[1], a[2], std::atof(a[3].c_str()));
    if (a.size() == 3 && a[0] == "kitti") return kitti(a[1], a[2]);
    if (a.size() == 5 && a[0] == "depth")
      return depth(a[1], a[2], std::atof(a[3].c_str()), std::atof(a[4].c_str()));
    if (a.size() == 6 && a[0] == "size")
      return size(a[1], std::atoi(a[2].c_str()), std::atoi(a[3].c_str()), std::atoi(a[4].c_str()),
                  a[5]);
    if (a.size() == 4 && a[0] == "color")
      return color(a[1], std::atoi(a[2].c_str()), std::atoi(a[3].c_str()));
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return fail("bad arguments (see the comment at the top of cli_check.cpp)");
}
