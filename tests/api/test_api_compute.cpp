// Tests of banet_compute through the C API (include/banet/banet.h): the disparity of the
// golden fixtures, every pixel format, the optional confidence and attention outputs, the
// fp16 storage option, create-from-memory and the per-stage timings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "banet/banet.h"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

struct ErrorStats {
  double max_abs = 0, mean_abs = 0;
};

ErrorStats compare(const std::vector<float>& actual, const std::vector<float>& expected) {
  EXPECT_EQ(actual.size(), expected.size());
  ErrorStats s;
  for (std::size_t i = 0; i < actual.size() && i < expected.size(); ++i) {
    const double e = std::fabs(static_cast<double>(actual[i]) - expected[i]);
    s.max_abs = std::max(s.max_abs, std::isnan(e) ? INFINITY : e);
    s.mean_abs += e;
  }
  s.mean_abs /= static_cast<double>(std::max<std::size_t>(actual.size(), 1));
  return s;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Max abs error <= 1e-3 px on every pixel, the limit of the C++ golden tests: PyTorch's
// float32 run is 1.2e-4 .. 2.2e-4 px from its float64 run, and we differ from it by the
// summation order (channel block 16 here, the CPU default) only.
TEST(ApiCompute, DisparityMatchesTheGoldenFixture) {
  const Fixture& f = fixture("75x209");
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const std::vector<float> disp = disparity(context.get(), f.pair);
  const ErrorStats e = compare(disp, f.file.floats("disp"));
  std::cout << "[api] 75x209 disparity vs PyTorch float32: max abs " << e.max_abs
            << " px, mean abs " << e.mean_abs << " px\n";
  EXPECT_LE(e.max_abs, 1e-3);
}

// Every pixel format reads the same pixels: BGR/RGBA/BGRA orderings and a row stride with
// slack give the RGB8 result bit for bit; GRAY8 equals RGB8 with R = G = B.
TEST(ApiCompute, EveryPixelFormatAndStrideReadsTheSamePixels) {
  const Pair& p = fixture("64x96").pair;
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const std::vector<float> rgb = disparity(context.get(), p);
  const std::size_t n = static_cast<std::size_t>(p.width) * p.height;

  auto run = [&](banet_pixel_format format, int bpp, std::ptrdiff_t stride,
                 const std::vector<std::uint8_t>& l, const std::vector<std::uint8_t>& r) {
    Plane out(p.width, p.height);
    banet_outputs outputs;
    banet_outputs_init(&outputs);
    outputs.disparity = out.plane();
    const banet_image li{p.width, p.height, stride, format, l.data()};
    const banet_image ri{p.width, p.height, stride, format, r.data()};
    EXPECT_EQ(banet_compute(context.get(), &li, &ri, &outputs), BANET_OK)
        << "format " << static_cast<int>(format) << ", bpp " << bpp << ": " << banet_last_error();
    return out.dense();
  };
  // Repacks RGB8 pixels: `order` gives the source channel of each output byte (3 = 255).
  auto repack = [&](const std::vector<std::uint8_t>& src, std::vector<int> order, int slack) {
    const std::size_t bpp = order.size(), stride = bpp * p.width + slack;
    std::vector<std::uint8_t> out(stride * p.height, 0xAB);
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x)
        for (std::size_t c = 0; c < bpp; ++c)
          out[y * stride + x * bpp + c] =
              order[c] == 3 ? 255 : src[(static_cast<std::size_t>(y) * p.width + x) * 3 + order[c]];
    return out;
  };
  const int w = p.width;
  EXPECT_TRUE(sameBits(
      run(BANET_PIXEL_BGR8, 3, 3 * w, repack(p.left, {2, 1, 0}, 0), repack(p.right, {2, 1, 0}, 0)),
      rgb));
  EXPECT_TRUE(sameBits(run(BANET_PIXEL_RGBA8, 4, 4 * w, repack(p.left, {0, 1, 2, 3}, 0),
                           repack(p.right, {0, 1, 2, 3}, 0)),
                       rgb));
  EXPECT_TRUE(sameBits(run(BANET_PIXEL_BGRA8, 4, 4 * w + 7, repack(p.left, {2, 1, 0, 3}, 7),
                           repack(p.right, {2, 1, 0, 3}, 7)),
                       rgb));
  EXPECT_TRUE(sameBits(run(BANET_PIXEL_RGB8, 3, 3 * w + 5, repack(p.left, {0, 1, 2}, 5),
                           repack(p.right, {0, 1, 2}, 5)),
                       rgb));

  // Gray: the green channel as the one byte, against RGB8 with it in every channel.
  const std::vector<std::uint8_t> gl = repack(p.left, {1}, 0), gr = repack(p.right, {1}, 0);
  std::vector<std::uint8_t> gl3(3 * n), gr3(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) {
    gl3[i] = gl[i / 3];
    gr3[i] = gr[i / 3];
  }
  const std::vector<float> gray = run(BANET_PIXEL_GRAY8, 1, w, gl, gr);
  EXPECT_TRUE(sameBits(gray, run(BANET_PIXEL_RGB8, 3, 3 * w, gl3, gr3)));
  for (float d : gray) ASSERT_TRUE(std::isfinite(d));
}

// PyTorch F.interpolate(scale_factor=4, mode='bilinear', align_corners=False) along one
// axis: the two source indices and the weight of the second.
struct Tap {
  int i0, i1;
  double t;
};
Tap tap(int dst, int src_size) {
  const double s = std::max((dst + 0.5) / 4.0 - 0.5, 0.0);
  const int i0 = std::min(static_cast<int>(s), src_size - 1);
  return {i0, std::min(i0 + 1, src_size - 1), s - i0};
}

// A 1/4-resolution map of the padded input upsampled ×4 and cropped to the input, as the
// library defines its confidence and attention outputs; `bad` (also h4 × w4) marks source
// pixels whose reference is ambiguous: the output pixels they touch become NaN.
std::vector<double> upsampleAndCrop(const Fixture& f, const std::vector<double>& quarter,
                                    const std::vector<bool>& bad) {
  const int h4 = f.metaInt("padded_height") / 4, w4 = f.metaInt("padded_width") / 4;
  const int top = f.metaInt("pad_top"), left = f.metaInt("pad_left");
  std::vector<double> out;
  for (int y = 0; y < f.pair.height; ++y)
    for (int x = 0; x < f.pair.width; ++x) {
      const Tap ty = tap(y + top, h4), tx = tap(x + left, w4);
      auto at = [&](int yy, int xx) { return quarter[static_cast<std::size_t>(yy) * w4 + xx]; };
      auto isBad = [&](int yy, int xx) { return bad[static_cast<std::size_t>(yy) * w4 + xx]; };
      const double v = (1 - ty.t) * ((1 - tx.t) * at(ty.i0, tx.i0) + tx.t * at(ty.i0, tx.i1)) +
                       ty.t * ((1 - tx.t) * at(ty.i1, tx.i0) + tx.t * at(ty.i1, tx.i1));
      const bool ambiguous =
          isBad(ty.i0, tx.i0) || isBad(ty.i0, tx.i1) || isBad(ty.i1, tx.i0) || isBad(ty.i1, tx.i1);
      out.push_back(ambiguous ? NAN : v);
    }
  return out;
}

// Largest |actual − expected| over the pixels whose expected value is not NaN.
double maxError(const std::vector<float>& actual, const std::vector<double>& expected,
                std::size_t* compared) {
  double m = 0;
  *compared = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    if (std::isnan(expected[i])) continue;
    ++*compared;
    m = std::max(m, std::fabs(actual[i] - expected[i]));
  }
  return m;
}

// The reference confidence at 1/4 resolution from the fixture's fused cost C (D × h4 × w4)
// and its d0: Σ softmax(C)[d] over |d − d0| ≤ 1. Pixels where a level lies within 1e-3 of
// the window's edge are ambiguous: d0's float32 noise can move the level in or out.
std::vector<double> referenceConfidence(const Fixture& f, std::vector<bool>* ambiguous) {
  const std::vector<float> cost = f.file.floats("cost"), d0 = f.file.floats("d0");
  const std::size_t hw = d0.size(), levels = cost.size() / hw;
  std::vector<double> conf(hw);
  ambiguous->assign(hw, false);
  for (std::size_t i = 0; i < hw; ++i) {
    double m = -INFINITY, sum = 0, mass = 0;
    for (std::size_t d = 0; d < levels; ++d) m = std::max(m, static_cast<double>(cost[d * hw + i]));
    for (std::size_t d = 0; d < levels; ++d) {
      const double e = std::exp(cost[d * hw + i] - m), distance = std::fabs(d - d0[i]);
      sum += e;
      if (distance <= 1) mass += e;
      if (std::fabs(distance - 1) < 1e-3) (*ambiguous)[i] = true;
    }
    conf[i] = mass / sum;
  }
  return conf;
}

// Confidence and attention: in [0, 1], written with their own strides (the gaps between
// rows untouched), equal to the reference upsampled and cropped, computed only when asked
// for, and the disparity stays bit-identical with them.
TEST(ApiCompute, ConfidenceAndAttentionOutputs) {
  const Fixture& f = fixture("75x209");
  const Pair& p = f.pair;
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  const std::vector<float> alone = disparity(context.get(), p);

  Plane disp(p.width, p.height, 3), conf(p.width, p.height, 5), att(p.width, p.height, 1);
  banet_outputs outputs;
  banet_outputs_init(&outputs);
  outputs.disparity = disp.plane();
  outputs.confidence = conf.plane();
  outputs.attention = att.plane();
  const banet_image l = p.leftImage(), r = p.rightImage();
  ASSERT_EQ(banet_compute(context.get(), &l, &r, &outputs), BANET_OK) << banet_last_error();
  EXPECT_TRUE(sameBits(disp.dense(), alone));
  for (const Plane* plane : {&disp, &conf, &att}) EXPECT_TRUE(plane->gapsUntouched());
  for (const Plane* plane : {&conf, &att})
    for (float v : plane->dense()) {
      ASSERT_GE(v, 0.0f);
      ASSERT_LE(v, 1.0f);
    }

  // Attention: the fixture's A (1 × h4 × w4), upsampled. A's own tolerance in the golden
  // tests is 1e-4 of its largest value (<= 1); interpolation weights sum to 1, so the same
  // bound holds after upsampling.
  const std::vector<float> a = f.file.floats("attn");
  const std::vector<double> want_att =
      upsampleAndCrop(f, std::vector<double>(a.begin(), a.end()), std::vector<bool>(a.size()));
  std::size_t n = 0;
  const double att_err = maxError(att.dense(), want_att, &n);
  // Confidence: a sum of probabilities whose logits (the fused costs) carry the float32
  // noise of agg0/agg1 (measured 8e-6 of their largest value in the golden tests); the
  // mass moves by about as much: measured 3e-6, so 1e-4 leaves a margin of 30x.
  std::vector<bool> ambiguous;
  const std::vector<double> want_conf =
      upsampleAndCrop(f, referenceConfidence(f, &ambiguous), ambiguous);
  std::size_t m = 0;
  const double conf_err = maxError(conf.dense(), want_conf, &m);
  std::cout << "[api] attention max abs error " << att_err << " over " << n << " px; confidence "
            << conf_err << " over " << m << " px\n";
  EXPECT_LE(att_err, 1e-4);
  EXPECT_LE(conf_err, 1e-4);
  EXPECT_GT(m, want_conf.size() * 9 / 10);  // ambiguity removes few pixels

  // Each optional output alone gives the same values.
  Plane conf_only(p.width, p.height), att_only(p.width, p.height);
  banet_outputs_init(&outputs);
  outputs.disparity = disp.plane();
  outputs.confidence = conf_only.plane();
  ASSERT_EQ(banet_compute(context.get(), &l, &r, &outputs), BANET_OK) << banet_last_error();
  EXPECT_TRUE(sameBits(conf_only.dense(), conf.dense()));
  banet_outputs_init(&outputs);
  outputs.disparity = disp.plane();
  outputs.attention = att_only.plane();
  ASSERT_EQ(banet_compute(context.get(), &l, &r, &outputs), BANET_OK) << banet_last_error();
  EXPECT_TRUE(sameBits(att_only.dense(), att.dense()));
  EXPECT_TRUE(sameBits(disp.dense(), alone));
}

// fp16 storage: the golden tests' limits for it (1.5 px max, 0.15 px mean, about twice the
// measured error of 11-bit storage over ~150 tensors, docs/model.md section 4).
TEST(ApiCompute, Fp16StoragePrecisionIsClose) {
  const Fixture& f = fixture("64x96");
  banet_options options;
  banet_options_init(&options);
  options.precision = BANET_PRECISION_FP16_STORAGE;
  ContextPtr context = createContext(&options);
  ASSERT_TRUE(context);
  const ErrorStats e = compare(disparity(context.get(), f.pair), f.file.floats("disp"));
  std::cout << "[api] 64x96 fp16 storage: max abs " << e.max_abs << " px, mean abs " << e.mean_abs
            << " px\n";
  EXPECT_LE(e.max_abs, 1.5);
  EXPECT_LE(e.mean_abs, 0.15);
}

// The model bytes are copied: the buffer may be freed before the context is used.
TEST(ApiCompute, CreateFromMemoryGivesTheSameBits) {
  const Pair& p = fixture("64x96").pair;
  banet_context* raw = nullptr;
  {
    std::vector<unsigned char> bytes = readBytes(weightsPath());
    ASSERT_EQ(banet_create_from_memory(bytes.data(), bytes.size(), nullptr, &raw), BANET_OK)
        << banet_last_error();
    std::fill(bytes.begin(), bytes.end(), 0);
  }
  ContextPtr from_memory(raw);
  ContextPtr from_file = createContext();
  ASSERT_TRUE(from_file);
  EXPECT_TRUE(sameBits(disparity(from_memory.get(), p), disparity(from_file.get(), p)));
}

// Profiling on: every stage has a time (device timestamps, or the host clock where the
// driver's are implausible), and the stages (serial on an in-order queue) fit in the wall
// time. Off: only the wall time. Before any compute: zeros. The source says which.
TEST(ApiCompute, TimingsPerStage) {
  const Pair& p = fixture("64x96").pair;
  banet_options options;
  banet_options_init(&options);
  options.profiling = 1;
  ContextPtr profiled = createContext(&options);
  ASSERT_TRUE(profiled);
  banet_timings t{};
  t.struct_size = sizeof(t);
  t.source = BANET_TIMING_DEVICE;
  ASSERT_EQ(banet_get_timings(profiled.get(), &t), BANET_OK) << banet_last_error();
  EXPECT_EQ(t.total_ms, 0.0);
  for (double ms : t.stage_ms) EXPECT_EQ(ms, 0.0);
  EXPECT_EQ(t.source, BANET_TIMING_NONE);

  disparity(profiled.get(), p);
  disparity(profiled.get(), p);  // the second pass: no kernel builds
  ASSERT_EQ(banet_get_timings(profiled.get(), &t), BANET_OK) << banet_last_error();
  EXPECT_TRUE(t.source == BANET_TIMING_DEVICE || t.source == BANET_TIMING_HOST)
      << banet_timing_source_name(t.source);
  double sum = 0;
  std::cout << "[api] 64x96 (" << banet_timing_source_name(t.source) << " times) total "
            << t.total_ms << " ms;";
  for (int s = 0; s < BANET_STAGE_COUNT; ++s) {
    std::cout << " " << banet_stage_name(static_cast<banet_stage>(s)) << " " << t.stage_ms[s];
    EXPECT_GT(t.stage_ms[s], 0.0) << banet_stage_name(static_cast<banet_stage>(s));
    sum += t.stage_ms[s];
  }
  std::cout << " ms\n";
  EXPECT_GT(t.total_ms, 0.0);
  // Device and host clocks differ: 5% slack (measured: stages 59 of 62 ms).
  EXPECT_LE(sum, 1.05 * t.total_ms);

  options.profiling = 0;
  ContextPtr plain = createContext(&options);
  ASSERT_TRUE(plain);
  disparity(plain.get(), p);
  ASSERT_EQ(banet_get_timings(plain.get(), &t), BANET_OK) << banet_last_error();
  EXPECT_GT(t.total_ms, 0.0);
  for (double ms : t.stage_ms) EXPECT_EQ(ms, 0.0);
  EXPECT_EQ(t.source, BANET_TIMING_NONE);
}

TEST(ApiCompute, DeviceInfoAndNames) {
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  banet_device_info info{};
  info.struct_size = sizeof(info);
  ASSERT_EQ(banet_get_device_info(context.get(), &info), BANET_OK) << banet_last_error();
  EXPECT_GT(std::strlen(info.name), 0u);
  EXPECT_EQ(std::string(info.version).rfind("OpenCL ", 0), 0u) << info.version;
  EXPECT_GT(info.compute_units, 0);
  EXPECT_GT(info.global_memory_bytes, 0u);

  EXPECT_STREQ(banet_version(), "0.1.0");
  EXPECT_STREQ(banet_status_name(BANET_BUSY), "BANET_BUSY");
  EXPECT_STREQ(banet_status_name(static_cast<banet_status>(42)), "BANET_UNKNOWN_STATUS");
  EXPECT_STREQ(banet_stage_name(BANET_STAGE_FEATURES), "features");
  EXPECT_STREQ(banet_stage_name(BANET_STAGE_REGRESSION_UPSAMPLE), "regression_upsample");
  EXPECT_STREQ(banet_stage_name(BANET_STAGE_COUNT), "unknown");
}

// A struct of a newer header (larger, struct_size says so): the known fields are read or
// written, the bytes after them left alone.
TEST(ApiCompute, LargerStructsOfNewerHeadersAreAccepted) {
  struct NewerOptions {
    banet_options known;
    unsigned char future[64];
  } options;
  banet_options_init(&options.known);
  options.known.struct_size = sizeof(options);
  std::memset(options.future, 0x5A, sizeof(options.future));
  ContextPtr context;
  {
    banet_context* raw = nullptr;
    ASSERT_EQ(banet_create(weightsPath().c_str(), &options.known, &raw), BANET_OK)
        << banet_last_error();
    context.reset(raw);
  }
  const Pair& p = fixture("64x96").pair;
  struct NewerOutputs {
    banet_outputs known;
    banet_plane future;
  } outputs;
  banet_outputs_init(&outputs.known);
  outputs.known.struct_size = sizeof(outputs);
  outputs.future = {nullptr, -1};
  Plane disp(p.width, p.height);
  outputs.known.disparity = disp.plane();
  const banet_image l = p.leftImage(), r = p.rightImage();
  ASSERT_EQ(banet_compute(context.get(), &l, &r, &outputs.known), BANET_OK) << banet_last_error();

  struct NewerInfo {
    banet_device_info known;
    unsigned char future[16];
  } info;
  std::memset(&info, 0x5A, sizeof(info));
  info.known.struct_size = sizeof(info);
  ASSERT_EQ(banet_get_device_info(context.get(), &info.known), BANET_OK) << banet_last_error();
  for (unsigned char b : info.future) EXPECT_EQ(b, 0x5A);
  struct NewerTimings {
    banet_timings known;
    double future;
  } timings;
  timings.known.struct_size = sizeof(timings);
  timings.future = -3;
  ASSERT_EQ(banet_get_timings(context.get(), &timings.known), BANET_OK) << banet_last_error();
  EXPECT_GT(timings.known.total_ms, 0.0);
  EXPECT_EQ(timings.future, -3);
}

}  // namespace
}  // namespace banet_api_test
