#include "stereo/pair_list.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "stereo/exit_codes.h"
#include "stereo/options.h"

namespace banet::stereo {

std::vector<PairJob> readPairList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ToolError(kExitInput, path + ": cannot read the pair list");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  auto resolve = [&folder](const std::string& p) {
    const std::filesystem::path file(p);
    return file.is_absolute() ? p : (folder / file).string();
  };
  std::vector<PairJob> jobs;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const auto hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    std::istringstream fields(text);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.empty()) continue;
    const std::string where = path + ":" + std::to_string(line) + ": ";
    if (f.size() != 3)
      throw ToolError(kExitInput, where + "expected \"left right output\", found " +
                                      std::to_string(f.size()) + " field(s)");
    if (disparityFormatOf(f[2]) == DisparityFormat::kUnknown)
      throw ToolError(kExitInput, where + "the output '" + f[2] + "' is neither .pfm nor .png");
    jobs.push_back({resolve(f[0]), resolve(f[1]), resolve(f[2]), line});
  }
  if (jobs.empty()) throw ToolError(kExitInput, path + ": no pairs in the list");
  return jobs;
}

}  // namespace banet::stereo
