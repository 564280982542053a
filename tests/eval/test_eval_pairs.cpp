// banet_eval's pair list ("left right gt"), through the list parser banet_stereo shares.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_test_paths.h"
#include "eval/eval_pairs.h"
#include "stereo/exit_codes.h"

namespace banet::eval {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = stereo::tempPath("pairs/" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(EvalPairs, ListPathsAreRelativeToTheList) {
  const std::string dir = std::filesystem::path(writeFile("l.png", "x")).parent_path().string();
  writeFile("r.png", "x");
  writeFile("g.pfm", "x");
  EvalOptions o;
  o.list = writeFile("ok.txt", "# left right gt\n\nl.png r.png g.pfm  # one\n");
  const auto pairs = pairsToEvaluate(o);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].left, dir + "/l.png");
  EXPECT_EQ(pairs[0].gt, dir + "/g.pfm");
  EXPECT_EQ(pairs[0].line, 3);
}

TEST(EvalPairs, BadListsAreInputErrorsWithTheLine) {
  writeFile("l.png", "x");
  writeFile("r.png", "x");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"l.png r.png\n", "two.txt:1: expected \"left right gt\", found 2 field(s)"},
      {"\nl.png r.png missing.pfm\n", "missing.txt:2: "},
      {"# nothing\n", "empty.txt: no pairs in the list"},
  };
  const char* names[] = {"two.txt", "missing.txt", "empty.txt"};
  for (size_t i = 0; i < cases.size(); ++i) {
    EvalOptions o;
    o.list = writeFile(names[i], cases[i].first);
    try {
      pairsToEvaluate(o);
      ADD_FAILURE() << names[i] << " accepted";
    } catch (const stereo::ToolError& e) {
      EXPECT_EQ(e.code(), stereo::kExitInput);
      EXPECT_NE(std::string(e.what()).find(cases[i].second), std::string::npos) << e.what();
    }
  }
  EvalOptions single;
  single.left = single.right = single.gt = stereo::tempPath("pairs/none.png");
  EXPECT_THROW(pairsToEvaluate(single), stereo::ToolError);
}

}  // namespace
}  // namespace banet::eval
