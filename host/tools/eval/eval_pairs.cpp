#include "eval/eval_pairs.h"

#include <filesystem>
#include <system_error>

#include "stereo/exit_codes.h"
#include "stereo/pair_list.h"

namespace banet::eval {

std::string pairLocation(const EvalOptions& options, const EvalPair& pair) {
  return pair.line > 0 ? stereo::listLocation(options.list, pair.line) : std::string();
}

std::vector<EvalPair> pairsToEvaluate(const EvalOptions& options) {
  std::vector<EvalPair> pairs;
  if (options.list.empty()) {
    pairs.push_back({options.left, options.right, options.gt, 0});
  } else {
    for (const stereo::ListLine& l : stereo::readListFile(options.list, {"left", "right", "gt"}))
      pairs.push_back({l.paths[0], l.paths[1], l.paths[2], l.line});
  }
  for (const EvalPair& p : pairs)
    for (const std::string* file : {&p.left, &p.right, &p.gt}) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(*file, ec))
        throw stereo::ToolError(stereo::kExitInput,
                                pairLocation(options, p) + *file + ": no such file");
    }
  return pairs;
}

}  // namespace banet::eval
