#include "stereo/pair_list.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "stereo/exit_codes.h"
#include "stereo/options.h"

namespace banet::stereo {

std::string listLocation(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

std::vector<ListLine> readListFile(const std::string& path,
                                   const std::vector<std::string>& field_names) {
  std::ifstream in(path);
  if (!in) throw ToolError(kExitInput, path + ": cannot read the pair list");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  auto resolve = [&folder](const std::string& p) {
    const std::filesystem::path file(p);
    return file.is_absolute() ? p : (folder / file).string();
  };
  std::string expected;
  for (const std::string& name : field_names) expected += (expected.empty() ? "" : " ") + name;
  std::vector<ListLine> lines;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const auto hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    std::istringstream fields(text);
    ListLine item;
    item.line = line;
    for (std::string w; fields >> w;) {
      item.fields.push_back(w);
      item.paths.push_back(resolve(w));
    }
    if (item.fields.empty()) continue;
    if (item.fields.size() != field_names.size())
      throw ToolError(kExitInput, listLocation(path, line) + "expected \"" + expected +
                                      "\", found " + std::to_string(item.fields.size()) +
                                      " field(s)");
    lines.push_back(std::move(item));
  }
  if (lines.empty()) throw ToolError(kExitInput, path + ": no pairs in the list");
  return lines;
}

std::vector<PairJob> readPairList(const std::string& path) {
  std::vector<PairJob> jobs;
  for (const ListLine& l : readListFile(path, {"left", "right", "output"})) {
    if (disparityFormatOf(l.paths[2]) == DisparityFormat::kUnknown)
      throw ToolError(kExitInput, listLocation(path, l.line) + "the output '" + l.fields[2] +
                                      "' is neither .pfm nor .png");
    jobs.push_back({l.paths[0], l.paths[1], l.paths[2], l.line});
  }
  return jobs;
}

}  // namespace banet::stereo
