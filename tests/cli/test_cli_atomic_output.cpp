// Outputs appear whole or not at all (host/tools/stereo/atomic_file.h): a write that fails
// part-way keeps the file of an earlier run and leaves nothing beside it. The failure is a
// file-size limit (RLIMIT_FSIZE with SIGXFSZ ignored: write() fails with EFBIG, as it fails
// with ENOSPC on a full disk), set only around the failing write.
#include <signal.h>
#include <sys/resource.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cli_test_paths.h"
#include "stereo/atomic_file.h"
#include "stereo/exit_codes.h"
#include "stereo/image_io.h"
#include "stereo/pfm.h"

namespace banet::stereo {
namespace {
namespace fs = std::filesystem;

// Files of this process may grow to `bytes` while it lives.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &limit) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<std::string> folderEntries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

// A fresh folder holding `name`, written by `write` at full size (well over the limit).
fs::path freshFolderWith(const std::string& folder, const std::string& name,
                         const std::function<void(const std::string&)>& write) {
  const fs::path dir = fs::path(tempPath(folder + "/x")).parent_path();
  fs::remove_all(dir);
  fs::create_directories(dir);
  write((dir / name).string());
  return dir;
}

constexpr rlim_t kLimitBytes = 8192;

cv::Mat noise(int rows, int cols, int type, int seed) {
  cv::Mat m(rows, cols, type);
  cv::theRNG().state = static_cast<std::uint64_t>(seed);
  cv::randu(m, 0, 255);
  return m;
}

using Writer = std::function<void(const std::string& path, const cv::Mat& values)>;

// `write` puts `first` in a fresh folder, then fails part-way on `second` under the limit:
// the folder must hold the first file as it was and nothing else; without the limit the
// second replaces it.
void expectFailedWriteKeepsTheEarlierFile(const std::string& name, const Writer& write,
                                          const cv::Mat& first, const cv::Mat& second) {
  const fs::path dir =
      freshFolderWith("atomic_" + name, name, [&](const std::string& p) { write(p, first); });
  const std::string path = (dir / name).string();
  const std::string good = fileBytes(path);
  ASSERT_GT(good.size(), kLimitBytes);
  {
    FileSizeLimit limit(kLimitBytes);
    ASSERT_TRUE(limit.ok());
    EXPECT_THROW(write(path, second), ToolError);
  }
  EXPECT_TRUE(fileBytes(path) == good) << name << ": the earlier file must be kept as it was";
  EXPECT_EQ(folderEntries(dir), std::vector<std::string>{name}) << "no partial file left";
  write(path, second);
  EXPECT_FALSE(fileBytes(path) == good);
  EXPECT_EQ(folderEntries(dir), std::vector<std::string>{name});
}

TEST(CliAtomicOutput, FailedPfmWriteKeepsTheEarlierFile) {
  expectFailedWriteKeepsTheEarlierFile("disp.pfm", writePfm, noise(64, 96, CV_32FC1, 1),
                                       noise(64, 96, CV_32FC1, 2));
}

TEST(CliAtomicOutput, FailedPngWriteKeepsTheEarlierFile) {
  expectFailedWriteKeepsTheEarlierFile("color.png", writeImage, noise(128, 128, CV_8UC3, 3),
                                       noise(128, 128, CV_8UC3, 4));
}

TEST(CliAtomicOutput, NonRegularTargetsAreWrittenInPlace) {
  // /dev/null must stay a device: renaming a temporary over it would replace it.
  writePfm("/dev/null", noise(4, 4, CV_32FC1, 5));
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(CliAtomicOutput, SymlinkTargetIsReplacedAndTheLinkKept) {
  const fs::path dir = freshFolderWith("atomic_link", "real.pfm", [&](const std::string& p) {
    writePfm(p, noise(8, 8, CV_32FC1, 6));
  });
  fs::create_symlink("real.pfm", dir / "link.pfm");
  const cv::Mat next = noise(8, 8, CV_32FC1, 7);
  writePfm((dir / "link.pfm").string(), next);
  EXPECT_TRUE(fs::is_symlink(dir / "link.pfm"));
  EXPECT_EQ(fileBytes((dir / "real.pfm").string()), fileBytes((dir / "link.pfm").string()));
  const cv::Mat back = readPfm((dir / "real.pfm").string());
  EXPECT_EQ(cv::norm(back, next, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace banet::stereo
