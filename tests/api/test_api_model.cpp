// Which network a context runs (banet_get_model_info) and BANet-3D through the C API: a
// BANet-3D model file is created from like a BANet-2D one (the network from its metadata),
// reports itself, and gives the reference disparity of its fixture pair.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "banet/banet.h"
#include "banet/banet.hpp"
#include "tests/api/api_test_support.h"

namespace banet_api_test {
namespace {

ContextPtr createFrom(const std::string& file, const banet_options* options = nullptr) {
  banet_context* context = nullptr;
  EXPECT_EQ(banet_create(dataPath(file).c_str(), options, &context), BANET_OK)
      << banet_last_error();
  return ContextPtr(context);
}

banet_model_info modelInfo(banet_context* context) {
  banet_model_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_model_info(context, &info), BANET_OK) << banet_last_error();
  return info;
}

TEST(ApiModel, ReportsTheNetworkOfEachFile) {
  ContextPtr two = createFrom("banet2d_fixture_weights.safetensors");
  ASSERT_TRUE(two);
  const banet_model_info a = modelInfo(two.get());
  EXPECT_EQ(a.network, BANET_NETWORK_2D);
  EXPECT_STREQ(a.name, "banet-2d");
  EXPECT_EQ(a.max_disparity, 192);
  EXPECT_EQ(a.disparity_planes, 48);
  EXPECT_EQ(a.weight_values, 5549753u);  // the elements of its 1079 tensors

  ContextPtr three = createFrom("banet3d_fixture_weights.safetensors");
  ASSERT_TRUE(three);
  const banet_model_info b = modelInfo(three.get());
  EXPECT_EQ(b.network, BANET_NETWORK_3D);
  EXPECT_STREQ(b.name, "banet-3d");
  EXPECT_EQ(b.disparity_planes, 48);
  EXPECT_EQ(b.weight_values, 3665953u);  // make_fixtures_3d.py's count
  // The C++ wrapper reports the same.
  const banet::Context wrapped =
      banet::Context::create(dataPath("banet3d_fixture_weights.safetensors"));
  EXPECT_STREQ(wrapped.modelInfo().name, "banet-3d");
}

TEST(ApiModel, InfoRejectsBadArguments) {
  banet_model_info info{};
  info.struct_size = sizeof(info);
  EXPECT_EQ(banet_get_model_info(nullptr, &info), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("context is NULL"), std::string::npos);
  ContextPtr context = createContext();
  ASSERT_TRUE(context);
  EXPECT_EQ(banet_get_model_info(context.get(), nullptr), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("info is NULL"), std::string::npos);
  info.struct_size = 4;
  EXPECT_EQ(banet_get_model_info(context.get(), &info), BANET_INVALID_ARGUMENT);
  EXPECT_NE(std::string(banet_last_error()).find("info->struct_size"), std::string::npos);
}

// BANet-3D's volumes have 8 channels: on buffers the automatic channel block is at most 8
// (16 would double them), unless the caller asks for another.
TEST(ApiModel, Banet3dDefaultsToAChannelBlockOfAtMostEight) {
  ContextPtr context = createFrom("banet3d_fixture_weights.safetensors");
  ASSERT_TRUE(context);
  banet_config_info config{};
  config.struct_size = sizeof(config);
  ASSERT_EQ(banet_get_config_info(context.get(), &config), BANET_OK) << banet_last_error();
  if (config.storage == BANET_STORAGE_BUFFER) {
    EXPECT_LE(config.channel_block, 8);
  }
  banet_options options;
  banet_options_init(&options);
  options.channel_block = 16;
  options.storage = BANET_STORAGE_BUFFER;
  ContextPtr sixteen = createFrom("banet3d_fixture_weights.safetensors", &options);
  ASSERT_TRUE(sixteen);
  ASSERT_EQ(banet_get_config_info(sixteen.get(), &config), BANET_OK) << banet_last_error();
  EXPECT_EQ(config.channel_block, 16);
}

// 1e-3 px: the golden bound (tests/model/test_banet3d_golden.cpp) through the C API's
// default configuration.
TEST(ApiModel, Banet3dGivesTheReferenceDisparity) {
  ContextPtr context = createFrom("banet3d_fixture_weights.safetensors");
  ASSERT_TRUE(context);
  const Fixture& f = fixture("70x100", "banet3d");
  const std::vector<float> disp = disparity(context.get(), f.pair);
  const std::vector<float> want = f.file.floats("disp");
  ASSERT_EQ(disp.size(), want.size());
  double max_abs = 0;
  for (std::size_t i = 0; i < disp.size(); ++i)
    max_abs = std::max(max_abs, std::fabs(static_cast<double>(disp[i]) - want[i]));
  std::cout << "[api] BANet-3D 70x100 disparity vs PyTorch float32: max abs " << max_abs << " px\n";
  EXPECT_LE(max_abs, 1e-3);
}

}  // namespace
}  // namespace banet_api_test
