// The --list file of banet_stereo.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_test_paths.h"
#include "stereo/exit_codes.h"
#include "stereo/pair_list.h"

namespace banet::stereo {
namespace {

std::string writeList(const std::string& name, const std::string& text) {
  const std::string path = tempPath("lists/" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(CliPairList, RelativeToTheListCommentsAndBlankLinesSkipped) {
  const std::string path = writeList(
      "ok.txt", "# header\n\n  a/l.png a/r.png out/d.pfm  \n/abs/l.png /abs/r.png d.png # x\n");
  const auto jobs = readPairList(path);
  ASSERT_EQ(jobs.size(), 2u);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  EXPECT_EQ(jobs[0].left, dir + "/a/l.png");
  EXPECT_EQ(jobs[0].output, dir + "/out/d.pfm");
  EXPECT_EQ(jobs[0].line, 3);
  EXPECT_EQ(jobs[1].left, "/abs/l.png");
  EXPECT_EQ(jobs[1].output, dir + "/d.png");
}

TEST(CliPairList, BadListsAreInputErrorsWithTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"l.png r.png\n", "two.txt:1: expected \"left right output\", found 2"},
      {"\nl.png r.png d.pfm extra\n", "four.txt:2: expected"},
      {"l.png r.png d.jpg\n", "jpg.txt:1: the output 'd.jpg' is neither .pfm nor .png"},
      {"# nothing\n\n", "empty.txt: no pairs"},
  };
  const char* names[] = {"two.txt", "four.txt", "jpg.txt", "empty.txt"};
  for (size_t i = 0; i < cases.size(); ++i) {
    try {
      readPairList(writeList(names[i], cases[i].first));
      ADD_FAILURE() << names[i] << " accepted";
    } catch (const ToolError& e) {
      EXPECT_EQ(e.code(), kExitInput);
      EXPECT_NE(std::string(e.what()).find(cases[i].second), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace banet::stereo
