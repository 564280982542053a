// bench_pointwise: times ops::PointwiseConv (per tile) against ops::Conv2d with k = 1,
// ops::DepthwiseConv3x3 (per tile width) and ops::Conv2dWinograd (per tile and transform
// size), by profiling events; prints ms and GFLOP/s.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "host/ops/conv2d.h"
#include "host/ops/conv2d_winograd.h"
#include "host/ops/depthwise_conv.h"
#include "host/ops/pointwise_conv.h"

namespace {

using banet::DeviceTensor;
using banet::KernelConfig;
using banet::Shape;
using banet::ops::Activation;
using banet::ops::PointwiseTile;
using banet::ops::WinogradTile;

struct Options {
  int runs = 20;
  int h = 120, w = 160;
  std::vector<int> cbs{8, 16};
  std::vector<PointwiseTile> tiles{{4, 2}, {4, 1}, {2, 4}, {2, 2}, {6, 1}};
  std::vector<int> dw_tiles{4, 8};
  std::vector<WinogradTile> wino_tiles{{0, 0, 0, 0}, {2, 2, 1, 2}, {1, 3, 2, 4}, {1, 2, 3, 4}};
  bool fp16 = false;
  bool pointwise = true, conv2d = true, depthwise = true, winograd = false;  // --ops
};

void printHelp() {
  std::printf(
      "usage: bench_pointwise [--runs N] [--size HxW] [--cb 8,16] [--tiles 4x2,8x1] [--fp16]\n"
      "                       [--dw-tiles 4,8] [--wino-tiles 2x2x1x2,1x3x2x4]\n"
      "                       [--ops pw,conv2d,dw,wino]\n"
      "Times 1x1 convs 64->128 and 128->64 and 128-channel depthwise 3x3 (stride 1 and 2)\n"
      "at HxW (default 120x160) by profiling events: median and minimum of N runs (default\n"
      "20) after two warm-ups, in ms and GFLOP/s. Runs ops::PointwiseConv with each tile\n"
      "(TWxOB = pixels x output blocks per work-item, default 4x2,4x1,2x4,2x2,6x1; 0x0 = the\n"
      "op's default, which is marked *), ops::Conv2d with k=1, and ops::DepthwiseConv3x3 with\n"
      "each --dw-tiles width (default 4,8). --cb: channel blocks (4, 8, 16; default 8,16).\n"
      "--fp16: fp16 storage instead of fp32. --ops: any of pw (PointwiseConv), conv2d, dw\n"
      "(default those three), wino: ops::Conv2dWinograd 3x3 64->64 and 96->48 (GFLOP/s as\n"
      "the direct conv's work) with each --wino-tiles OBxTTxNPxWM (output blocks x tiles x\n"
      "positions at a time x output tile side 2 or 4; default 0x0x0x0 (the op's default,\n"
      "marked *),2x2x1x2,1x3x2x4,1x2x3x4).\n"
      "Device: env BANET_DEVICE (see banet_devices --help).\n");
}

template <typename T>
std::vector<T> parseList(const std::string& text, T (*parse)(const std::string&)) {
  std::vector<T> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(parse(item));
  return out;
}

int parseInt(const std::string& s) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v < 0 || v > 1 << 20)
    throw std::invalid_argument("not a count: '" + s + "'");
  return static_cast<int>(v);
}

std::pair<int, int> parsePair(const std::string& s) {
  const auto x = s.find('x');
  if (x == std::string::npos) throw std::invalid_argument("expected AxB, got '" + s + "'");
  return {parseInt(s.substr(0, x)), parseInt(s.substr(x + 1))};
}

std::string parseOp(const std::string& s) {
  if (s != "pw" && s != "conv2d" && s != "dw" && s != "wino")
    throw std::invalid_argument("--ops takes pw, conv2d, dw, wino; got '" + s + "'");
  return s;
}

PointwiseTile parseTile(const std::string& s) {
  const auto [tw, ob] = parsePair(s);
  return {tw, ob};
}

WinogradTile parseWinogradTile(const std::string& s) {
  const std::vector<int> v = parseList<int>(
      [&] {
        std::string t = s;
        std::replace(t.begin(), t.end(), 'x', ',');
        return t;
      }(),
      parseInt);
  if (v.size() != 4) throw std::invalid_argument("expected OBxTTxNPxWM, got '" + s + "'");
  return {v[0], v[1], v[2], v[3]};
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--runs") {
      o.runs = std::max(1, parseInt(value()));
    } else if (arg == "--size") {
      std::tie(o.h, o.w) = parsePair(value());
    } else if (arg == "--cb") {
      o.cbs = parseList<int>(value(), parseInt);
    } else if (arg == "--tiles") {
      o.tiles = parseList<PointwiseTile>(value(), parseTile);
    } else if (arg == "--dw-tiles") {
      o.dw_tiles = parseList<int>(value(), parseInt);
    } else if (arg == "--wino-tiles") {
      o.wino_tiles = parseList<WinogradTile>(value(), parseWinogradTile);
    } else if (arg == "--ops") {
      o.pointwise = o.conv2d = o.depthwise = o.winograd = false;
      for (const std::string& op : parseList<std::string>(value(), parseOp)) {
        o.pointwise |= op == "pw";
        o.conv2d |= op == "conv2d";
        o.depthwise |= op == "dw";
        o.winograd |= op == "wino";
      }
    } else if (arg == "--fp16") {
      o.fp16 = true;
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "' (try --help)");
    }
  }
  return o;
}

std::vector<float> randomValues(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (auto& x : v) x = dist(gen);
  return v;
}

struct Timing {
  double median_ms, min_ms;
};

// Kernel times of `runs` launches after two warm-ups (the first compiles). The minimum is
// printed too: on a shared machine it is the steadier number for comparing tiles.
Timing measure(banet::runtime::Runtime& rt, int runs, const std::function<void()>& enqueue) {
  enqueue();
  enqueue();
  rt.takeLaunchRecords();
  for (int i = 0; i < runs; ++i) enqueue();
  std::vector<double> ms;
  for (const auto& r : rt.takeLaunchRecords()) ms.push_back(r.milliseconds);
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms.front()};
}

void report(const KernelConfig& config, const std::string& layer, const std::string& impl, Timing t,
            double flops) {
  std::printf("%-9s %-20s %-24s median %7.3f ms %6.1f GFLOP/s   min %7.3f ms %6.1f GFLOP/s\n",
              config.name().c_str(), layer.c_str(), impl.c_str(), t.median_ms,
              flops / (t.median_ms * 1e6), t.min_ms, flops / (t.min_ms * 1e6));
}

void benchPointwise(banet::runtime::Runtime& rt, const Options& o, const KernelConfig& config,
                    int cin, int cout) {
  const Shape in_shape{cin, o.h, o.w};
  DeviceTensor in(rt, in_shape, config);
  banet::upload(rt, randomValues(in_shape.elements(), 1), in);
  DeviceTensor out(rt, {cout, o.h, o.w}, config);
  const auto weight = randomValues(static_cast<std::size_t>(cout) * cin, 2);
  const auto bias = randomValues(cout, 3);
  const double flops = 2.0 * cin * cout * o.h * o.w;
  const std::string layer = "pw " + std::to_string(cin) + "->" + std::to_string(cout) + " " +
                            std::to_string(o.h) + "x" + std::to_string(o.w);

  for (const PointwiseTile& tile : o.pointwise ? o.tiles : std::vector<PointwiseTile>{}) {
    banet::ops::PointwiseConv pw(rt, {cin, cout, Activation::kRelu6}, weight, bias, config, tile);
    const Timing t = measure(rt, o.runs, [&] { pw.enqueue(in, out); });
    const PointwiseTile& used = pw.tile();
    const PointwiseTile def =
        banet::ops::defaultPointwiseTile(rt.resolve(config), rt.device().native_float_width, cout);
    const bool is_default = used.width == def.width && used.out_blocks == def.out_blocks;
    report(config, layer,
           "PointwiseConv TW" + std::to_string(used.width) + " OB" +
               std::to_string(used.out_blocks) + (is_default ? " *" : ""),
           t, flops);
  }
  if (!o.conv2d) return;
  banet::ops::Conv2d conv(rt, {cin, cout, 1, 1, Activation::kRelu6}, weight, bias, config);
  report(config, layer, "Conv2d k=1", measure(rt, o.runs, [&] { conv.enqueue(in, out); }), flops);
}

void benchDepthwise(banet::runtime::Runtime& rt, const Options& o, const KernelConfig& config,
                    int channels, int stride) {
  const Shape in_shape{channels, o.h, o.w};
  DeviceTensor in(rt, in_shape, config);
  banet::upload(rt, randomValues(in_shape.elements(), 1), in);
  const auto weight = randomValues(static_cast<std::size_t>(channels) * 9, 2);
  const auto bias = randomValues(channels, 3);
  const std::string layer = "dw " + std::to_string(channels) + " s" + std::to_string(stride) + " " +
                            std::to_string(o.h) + "x" + std::to_string(o.w);
  for (int tw : o.dw_tiles) {
    banet::ops::DepthwiseConv3x3 dw(rt, {channels, stride, Activation::kRelu6}, weight, bias,
                                    config, tw);
    const Shape own = dw.outputShape(in_shape);
    DeviceTensor out(rt, own, config);
    const double flops = 2.0 * 9 * channels * own.h * own.w;
    const bool is_default = dw.tileWidth() == banet::ops::DepthwiseConv3x3::kDefaultTileWidth;
    report(config, layer,
           "DepthwiseConv3x3 TW" + std::to_string(dw.tileWidth()) + (is_default ? " *" : ""),
           measure(rt, o.runs, [&] { dw.enqueue(in, out); }), flops);
  }
}

void benchWinograd(banet::runtime::Runtime& rt, const Options& o, const KernelConfig& config,
                   int cin, int cout) {
  const Shape in_shape{cin, o.h, o.w};
  DeviceTensor in(rt, in_shape, config);
  banet::upload(rt, randomValues(in_shape.elements(), 1), in);
  DeviceTensor out(rt, {cout, o.h, o.w}, config);
  const auto weight = randomValues(static_cast<std::size_t>(cout) * cin * 9, 2);
  const auto bias = randomValues(cout, 3);
  const double flops = 2.0 * 9 * cin * cout * o.h * o.w;
  const std::string layer = "3x3 " + std::to_string(cin) + "->" + std::to_string(cout) + " " +
                            std::to_string(o.h) + "x" + std::to_string(o.w);
  const WinogradTile def = banet::ops::winogradTile(cout, rt.resolve(config));
  for (const WinogradTile& asked : o.wino_tiles) {
    const WinogradTile tile = asked.output_blocks == 0 ? def : asked;
    banet::ops::Conv2dWinograd conv(rt, cin, cout, Activation::kRelu6, weight, bias, config, tile);
    const bool is_default = tile.output_blocks == def.output_blocks && tile.tiles == def.tiles &&
                            tile.positions == def.positions && tile.size == def.size;
    report(config, layer,
           "Winograd F" + std::to_string(tile.size) + " " + std::to_string(tile.output_blocks) +
               "x" + std::to_string(tile.tiles) + "x" + std::to_string(tile.positions) +
               (is_default ? " *" : ""),
           measure(rt, o.runs, [&] { conv.enqueue(in, out, {}, "winograd"); }), flops);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      printHelp();
      return 0;
    }
  try {
    const Options o = parseArgs(argc, argv);
    banet::runtime::RuntimeOptions ro;
    ro.profiling = true;
    banet::runtime::Runtime rt(ro);
    std::printf("device: %s; %d runs each; * = the op's default tile\n", rt.device().name.c_str(),
                o.runs);
    for (int cb : o.cbs) {
      const KernelConfig config{o.fp16 ? banet::Precision::kF16Storage : banet::Precision::kF32,
                                cb};
      if (o.pointwise || o.conv2d) {
        benchPointwise(rt, o, config, 64, 128);
        benchPointwise(rt, o, config, 128, 64);
      }
      if (o.depthwise) {
        benchDepthwise(rt, o, config, 128, 1);
        benchDepthwise(rt, o, config, 128, 2);
      }
      if (o.winograd) {
        benchWinograd(rt, o, config, 64, 64);
        benchWinograd(rt, o, config, 96, 48);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pointwise: %s\n", e.what());
    return 1;
  }
}
