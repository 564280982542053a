// List files of the tools: one item a line, whitespace-separated fields; blank lines and
// text after '#' are ignored; relative paths are relative to the list's folder.
// banet_stereo's --list has "left right output" lines, banet_eval's "left right gt".
#pragma once

#include <string>
#include <vector>

namespace banet::stereo {

struct ListLine {
  std::vector<std::string> fields;  // as written, one per field name
  std::vector<std::string> paths;   // the fields resolved against the list's folder
  int line = 0;                     // in the list file, for messages
};

// Every non-empty line must have exactly field_names.size() fields; the message of a bad
// line names them ("expected \"left right gt\""). Throws ToolError(kExitInput) for an
// unreadable list, a bad line or a list without lines.
std::vector<ListLine> readListFile(const std::string& path,
                                   const std::vector<std::string>& field_names);

// "path:LINE: " for messages about one line of a list.
std::string listLocation(const std::string& path, int line);

struct PairJob {
  std::string left, right, output;
  int line = 0;  // in the list file, for messages
};

// banet_stereo's list: readListFile with "left right output", and an output that is
// neither .pfm nor .png is an error too.
std::vector<PairJob> readPairList(const std::string& path);

}  // namespace banet::stereo
