// bench_layout: whole BANet-2D forward time per tensor layout / storage precision, measured
// in one run with the configurations interleaved round by round, so machine noise hits
// them alike. The numbers behind docs/layout.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "host/model/network.h"

namespace {

using namespace banet;

void usage() {
  std::printf(
      "usage: bench_layout [--model PATH] [--size WxH] [--runs N]\n"
      "Times one BANet-2D forward (upload, all launches, one wait, read-back) for f32 with\n"
      "channel blocks 4, 8 and 16 and for fp16 storage with block 8, interleaved round by\n"
      "round; prints median and minimum wall ms and the ratio of medians to f32_cb8.\n"
      "Defaults: --model tests/data/banet2d_fixture_weights.safetensors --size 224x96\n"
      "--runs 7. Device: env BANET_DEVICE.\n");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_path = "tests/data/banet2d_fixture_weights.safetensors";
  int width = 224, height = 96, runs = 7;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      usage();
      return 0;
    } else if (a == "--model" && has_value) {
      model_path = argv[++i];
    } else if (a == "--size" && has_value &&
               std::sscanf(argv[i + 1], "%dx%d", &width, &height) == 2) {
      ++i;
    } else if (a == "--runs" && has_value) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "bench_layout: bad argument '%s' (try --help)\n", a.c_str());
      return 2;
    }
  }
  try {
    runtime::Runtime rt;
    const std::vector<KernelConfig> configs = {{Precision::kF32, 4},
                                               {Precision::kF32, 8},
                                               {Precision::kF32, 16},
                                               {Precision::kF16Storage, 8}};
    const auto weights = model::SafeTensors::fromFile(model_path);
    std::vector<model::Network> nets;
    for (const auto& c : configs) nets.push_back(model::Network::load(rt, weights, c));

    std::mt19937 gen(1);
    std::vector<std::uint8_t> left(static_cast<std::size_t>(width) * height * 3),
        right(left.size());
    for (auto& p : left) p = static_cast<std::uint8_t>(gen());
    for (std::size_t i = 0; i < right.size(); ++i) right[i] = left[(i + 3 * 8) % left.size()];
    const ops::HostImage l{width, height, width * 3, ops::PixelFormat::kRGB8, left.data()};
    const ops::HostImage r{width, height, width * 3, ops::PixelFormat::kRGB8, right.data()};
    std::vector<float> disp(static_cast<std::size_t>(width) * height);

    std::fprintf(stderr, "device: %s; %dx%d; warming up (builds kernels)\n",
                 rt.device().name.c_str(), width, height);
    for (auto& n : nets) n.compute(l, r, disp.data(), width * 4);
    std::vector<std::vector<double>> ms(configs.size());
    for (int run = 0; run < runs; ++run) {
      for (std::size_t c = 0; c < nets.size(); ++c) {
        const auto t0 = std::chrono::steady_clock::now();
        nets[c].compute(l, r, disp.data(), width * 4);
        ms[c].push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
      std::fprintf(stderr, "\rround %d/%d", run + 1, runs);
    }
    std::fprintf(stderr, "\n");
    const double base = median(ms[1]);
    std::printf("%-10s %12s %12s %10s\n", "config", "median ms", "min ms", "vs cb8");
    for (std::size_t c = 0; c < configs.size(); ++c)
      std::printf("%-10s %12.1f %12.1f %9.2fx\n", configs[c].name().c_str(), median(ms[c]),
                  *std::min_element(ms[c].begin(), ms[c].end()), median(ms[c]) / base);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_layout: %s\n", e.what());
    return 1;
  }
}
