// Which network a model file holds (host/model/network.cpp, networkOf): the metadata's
// `model` decides, a file without it is told by its keys, and a file that is neither
// network, or claims to be the other one, or mixes the two key sets, is refused with a
// ModelFormatError that says what it found.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "host/model/network.h"
#include "tests/model/editable_safetensors.h"
#include "tests/support/test_support.h"

namespace banet::model {
namespace {

using test_files::EditableFile;
using test_files::expectRejected;
using test_files::loadBytes;
using test_files::readBytes;

std::vector<unsigned char> fixtureBytes(const char* network) {
  return readBytes(std::string(BANET_TEST_DATA_DIR) + "/" + network +
                   "_fixture_weights.safetensors");
}

// One test: each load builds the network's programs (one process builds them once).
TEST(NetworkLoader, TheMetadataOrElseTheKeysNameTheNetwork) {
  EXPECT_EQ(loadBytes(fixtureBytes("banet2d")).graph().network, "banet-2d");
  EXPECT_EQ(loadBytes(fixtureBytes("banet3d")).graph().network, "banet-3d");
  for (const char* network : {"banet2d", "banet3d"}) {
    EditableFile f(fixtureBytes(network));
    f.header["__metadata__"].erase("model");
    EXPECT_EQ(loadBytes(f.bytes()).graph().network,
              std::string(network) == "banet2d" ? "banet-2d" : "banet-3d");
  }
}

TEST(NetworkLoader, RefusesAnotherModel) {
  EditableFile f(fixtureBytes("banet2d"));
  f.header["__metadata__"]["model"] = "psmnet";
  expectRejected(f.bytes(), {"'psmnet'", "banet-2d and banet-3d"});
}

TEST(NetworkLoader, RefusesAFileThatMixesTheTwoKeySets) {
  // BANet-2D's weights with its desc renamed to BANet-3D's, and no name in the metadata.
  EditableFile f(fixtureBytes("banet2d"));
  f.header["__metadata__"].erase("model");
  f.renameKeys([](const std::string& k) {
    return k.rfind("build_cv.desc.", 0) == 0 ? k.substr(std::string("build_cv.").size()) : k;
  });
  expectRejected(f.bytes(), {"mixes BANet-2D keys", "BANet-3D keys", "neither network"});
}

TEST(NetworkLoader, AFileNamedAsTheOtherNetworkFailsItsKeyCheck) {
  EditableFile two(fixtureBytes("banet2d"));
  two.header["__metadata__"]["model"] = "banet-3d";
  expectRejected(two.bytes(), {"does not match BANet-3D (the file's metadata says banet-3d)",
                               "missing key(s)", "corr_stem.conv.weight", "unexpected key(s)"});
  EditableFile three(fixtureBytes("banet3d"));
  three.header["__metadata__"]["model"] = "banet-2d";
  expectRejected(three.bytes(), {"does not match BANet-2D (the file's metadata says banet-2d)",
                                 "build_cv.desc.weight", "unexpected key(s)"});
}

TEST(NetworkLoader, RefusesAMisShapedOrTruncatedBanet3dFile) {
  EditableFile f(fixtureBytes("banet3d"));
  auto& w = f.header["cost_agg1.upconv3.weight"];  // [16, 1, 4, 4, 4] F16
  w["shape"] = {16, 1, 4, 4, 2};
  const std::size_t begin = w["data_offsets"][0].get<std::size_t>();
  w["data_offsets"] = {begin, begin + 16 * 4 * 4 * 2 * 2};
  expectRejected(f.bytes(), {"cost_agg1.upconv3.weight", "[16, 1, 4, 4, 4]"});
  std::vector<unsigned char> cut = fixtureBytes("banet3d");
  cut.resize(cut.size() / 2);
  EXPECT_THROW(loadBytes(cut), ModelFormatError);
  EditableFile d(fixtureBytes("banet3d"));
  d.header["__metadata__"]["num_disp"] = "64";
  expectRejected(d.bytes(), {"num_disp = 64", "this BANet-3D needs D = 48"});
}

}  // namespace
}  // namespace banet::model
