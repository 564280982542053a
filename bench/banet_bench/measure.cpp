#include "bench/banet_bench/measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include "bench/banet_bench/layer_cost.h"

namespace banet::bench {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Of the finite values; NaN when there are none (every run's time unknown).
double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? NAN : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// "device", "host" or "n/a" for one launch over the runs; "mixed" when runs differ.
std::string combineSources(const std::string& a, const std::string& b) {
  if (a == b || b == "n/a") return a;
  if (a == "n/a") return b;
  return "mixed";
}

std::string precisionText(const KernelConfig& c) {
  return c.fp16_emulated ? std::string("fp16-emulated") : std::string(precisionName(c.precision));
}

}  // namespace

double timedPass(Session& s, const StereoPair& pair, std::vector<float>& disparity) {
  disparity.resize(static_cast<std::size_t>(pair.width()) * pair.height());
  const auto t0 = Clock::now();
  s.net->compute(pair.left(), pair.right(), disparity.data(),
                 static_cast<std::ptrdiff_t>(pair.width() * sizeof(float)));
  return msSince(t0);
}

StereoPair::StereoPair(int width, int height) : width_(width), height_(height) {
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  left_.resize(row * height);
  right_.resize(left_.size());
  std::mt19937 gen(1);
  for (auto& p : left_) p = static_cast<std::uint8_t>(gen());
  const int shift = std::min(8, width - 1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c)
        right_[y * row + x * 3 + c] = left_[y * row + std::min(width - 1, x + shift) * 3 + c];
}

ops::HostImage StereoPair::left() const {
  return {width_, height_, width_ * 3, ops::PixelFormat::kRGB8, left_.data()};
}
ops::HostImage StereoPair::right() const {
  return {width_, height_, width_ * 3, ops::PixelFormat::kRGB8, right_.data()};
}

Session startSession(const BenchOptions& options, std::pair<int, int> first_size) {
  Session s;
  auto t0 = Clock::now();
  runtime::RuntimeOptions ro;
  ro.device = options.device;
  ro.profiling = true;
  ro.cache_dir = options.kernel_cache_dir;
  ro.config = options.config;
  s.rt = std::make_unique<runtime::Runtime>(ro);
  s.startup.runtime_ms = msSince(t0);

  // Resolved, so the name the output prints is the one the kernels are built for (and a
  // configuration the device cannot run fails here, with its reason).
  // The file is read first: its network's channel block preference enters the default.
  t0 = Clock::now();
  const model::SafeTensors weights = model::SafeTensors::fromFile(options.model);
  const KernelConfig config =
      s.rt->resolve(s.rt->defaultConfig(model::preferredChannelBlock(weights)));
  const std::uint64_t before = s.rt->allocatedBytes();
  model::NetworkOptions net_options;
  net_options.expand_fusion = options.fusion;
  net_options.fuse_projections = !options.no_project_fusion;
  s.net =
      std::make_unique<model::Network>(model::Network::load(*s.rt, weights, config, net_options));
  s.startup.load_ms = msSince(t0);
  s.weight_bytes = s.rt->allocatedBytes() - before;

  const StereoPair pair(first_size.first, first_size.second);
  std::vector<float> disparity;
  const std::uint64_t before_tensors = s.rt->allocatedBytes();
  s.startup.first_compute_ms = timedPass(s, pair, disparity);
  s.size = first_size;
  s.size_bytes = s.rt->allocatedBytes() - before_tensors;
  s.startup.program_builds = s.rt->programBuilds();
  s.startup.programs_loaded = s.rt->binaryCacheStats().loaded;
  s.rt->takeLaunchRecords();
  return s;
}

SizeResult measureSize(Session& s, int width, int height, int warmup, int runs) {
  SizeResult r;
  r.width = width;
  r.height = height;
  const ops::ImagePadding pad = ops::imagePadding(width, height);
  r.padded_width = pad.paddedWidth(width);
  r.padded_height = pad.paddedHeight(height);

  const StereoPair pair(width, height);
  std::vector<float> disparity;
  const std::uint64_t before = s.rt->allocatedBytes();
  for (int i = 0; i < warmup; ++i) timedPass(s, pair, disparity);
  if (warmup == 0 && s.size != std::make_pair(width, height)) timedPass(s, pair, disparity);
  if (s.size != std::make_pair(width, height)) {
    s.size = {width, height};
    s.size_bytes = s.rt->allocatedBytes() - before;
  }
  r.allocated_bytes = s.size_bytes;
  r.tensor_bytes = s.net->tensorBytes();
  r.unshared_tensor_bytes = s.net->unsharedTensorBytes();
  s.rt->takeLaunchRecords();

  // Launches keyed by label, kernel and occurrence, in the order of the first run.
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> times;
  std::map<std::string, std::string> sources;
  std::map<std::string, runtime::LaunchRecord> first;
  for (int run = 0; run < runs; ++run) {
    r.wall_ms.push_back(timedPass(s, pair, disparity));
    std::map<std::string, int> seen;
    for (const auto& rec : s.rt->takeLaunchRecords()) {
      const std::string base = rec.label + "|" + rec.kernel;
      const std::string key = base + "|" + std::to_string(seen[base]++);
      if (!first.count(key)) {
        order.push_back(key);
        first.emplace(key, rec);
      }
      times[key].push_back(rec.milliseconds);
      const std::string source =
          std::isfinite(rec.milliseconds) ? runtime::timingSourceName(rec.source) : "n/a";
      const auto known = sources.find(key);
      sources[key] = known == sources.end() ? source : combineSources(known->second, source);
    }
  }
  r.median_ms = median(r.wall_ms);
  r.min_ms = *std::min_element(r.wall_ms.begin(), r.wall_ms.end());
  r.max_ms = *std::max_element(r.wall_ms.begin(), r.wall_ms.end());

  const model::Graph& graph = s.net->graph();
  std::map<std::string, const model::LayerSpec*> layers;
  for (const auto& l : graph.layers) layers[l.name] = &l;
  std::map<std::string, int> launches_per_label;
  for (const auto& key : order) ++launches_per_label[first.at(key).label];

  r.stages.resize(kStages);
  for (int i = 0; i < kStages; ++i) r.stages[i].name = stageName(i);
  for (const auto& key : order) {
    const runtime::LaunchRecord& rec = first.at(key);
    KernelStat k;
    k.kernel = rec.kernel;
    k.label = rec.label;
    k.variant = rec.variant;
    k.config = rec.config.name();
    k.precision = precisionText(rec.config);
    k.storage = storageName(rec.config.storage);
    k.timing_source = sources.at(key);
    k.dims = rec.global.dims;
    for (int d = 0; d < 3; ++d) {
      k.global[d] = rec.global.size[d];
      k.local[d] = rec.local.size[d];
    }
    k.median_ms = median(times.at(key));
    r.timing_source =
        r.kernels.empty() ? k.timing_source : combineSources(r.timing_source, k.timing_source);
    const auto layer = layers.find(rec.label);
    if (layer != layers.end()) {
      const LayerCost c =
          layerCost(graph, *layer->second, r.padded_width, r.padded_height, s.net->config());
      const double share = 1.0 / launches_per_label.at(rec.label);
      k.macs = c.macs * share;
      k.bytes = c.bytes * share;
      k.layer_kind = model::layerKindName(layer->second->kind);
    }
    const int stage = static_cast<int>(graph.stageOf(rec.label));  // the network's own
    k.stage = stageName(stage);
    r.stages[stage].ms += k.median_ms;
    r.stages[stage].macs += k.macs;
    ++r.stages[stage].launches;
    r.kernel_sum_ms += k.median_ms;
    r.macs += k.macs;
    r.kernels.push_back(std::move(k));
  }
  return r;
}

}  // namespace banet::bench
