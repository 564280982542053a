// The --list file: one pair a line, "left right output", whitespace-separated; blank lines
// and text after '#' are ignored; relative paths are relative to the list's folder.
#pragma once

#include <string>
#include <vector>

namespace banet::stereo {

struct PairJob {
  std::string left, right, output;
  int line = 0;  // in the list file, for messages
};

// Throws ToolError(kExitInput) for an unreadable list, a line without exactly three
// fields, an output that is neither .pfm nor .png, or a list without pairs.
std::vector<PairJob> readPairList(const std::string& path);

}  // namespace banet::stereo
