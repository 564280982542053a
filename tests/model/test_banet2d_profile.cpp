// A by-hand profile of one BANet-2D forward pass (not run by default):
//   POCL_CACHE_DIR=$PWD/build/pocl-cache build/bin/banet_tests
//       --gtest_filter='Banet2dProfile.*' --gtest_also_run_disabled_tests   (one line)
// Prints the device time per layer kind and the slowest layers from profiling events, for
// the 75x209 fixture pair (padded to 96x224). BANET_PROFILE_CB picks the block (default 8).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>

#include "host/model/network.h"

namespace banet::model {
namespace {

TEST(Banet2dProfile, DISABLED_ForwardAt96x224) {
  runtime::RuntimeOptions options;
  options.profiling = true;
  runtime::Runtime rt(options);
  const char* cb_env = std::getenv("BANET_PROFILE_CB");
  const KernelConfig config{Precision::kF32, cb_env ? std::atoi(cb_env) : 8};
  Network model = Network::load(
      rt, std::string(BANET_TEST_DATA_DIR) + "/banet2d_fixture_weights.safetensors", config);
  const int w = 209, h = 75;
  std::vector<std::uint8_t> left(3u * w * h), right(3u * w * h);
  for (std::size_t i = 0; i < left.size(); ++i) {
    left[i] = static_cast<std::uint8_t>((i * 37) % 251);
    right[i] = static_cast<std::uint8_t>((i * 37 + 15) % 251);
  }
  const ops::HostImage li{w, h, 3 * w, ops::PixelFormat::kRGB8, left.data()};
  const ops::HostImage ri{w, h, 3 * w, ops::PixelFormat::kRGB8, right.data()};
  std::vector<float> disp(static_cast<std::size_t>(w) * h);
  model.compute(li, ri, disp.data(), w * 4);  // builds every kernel for this size
  rt.takeLaunchRecords();

  const int runs = 5;
  std::map<std::string, double> by_layer;
  double wall = 0;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    model.compute(li, ri, disp.data(), w * 4);
    wall +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& rec : rt.takeLaunchRecords()) by_layer[rec.label] += rec.milliseconds / runs;
  }
  std::map<std::string, double> by_kind;
  std::map<std::string, std::string> kind_of;
  for (const auto& l : model.graph().layers) kind_of[l.name] = layerKindName(l.kind);
  double device = 0;
  for (const auto& [label, ms] : by_layer) {
    by_kind[kind_of.count(label) ? kind_of[label] : label] += ms;
    device += ms;
  }
  std::cout << "forward 75x209 (96x224) " << config.name() << " on " << rt.device().name
            << ": wall " << wall / runs << " ms, device (sum of kernels) " << device << " ms, "
            << by_layer.size() << " launches, " << model.tensorBytes() / 1e6 << " MB of tensors\n";
  for (const auto& [kind, ms] : by_kind) std::cout << "  " << kind << ": " << ms << " ms\n";
  std::vector<std::pair<double, std::string>> slowest;
  for (const auto& [label, ms] : by_layer) slowest.emplace_back(ms, label);
  std::sort(slowest.rbegin(), slowest.rend());
  for (std::size_t i = 0; i < 12 && i < slowest.size(); ++i)
    std::cout << "  " << slowest[i].second << ": " << slowest[i].first << " ms\n";
}

}  // namespace
}  // namespace banet::model
