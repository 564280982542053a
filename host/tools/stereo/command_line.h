// The command-line grammar the tools share: "--name value", "--name=value" and bare flags.
#pragma once

#include <functional>
#include <map>
#include <string>

namespace banet::stereo {

// Stores a value; returns "" or what is wrong with it ("needs a number > 0").
using OptionSetter = std::function<std::string(const std::string&)>;

// Walks argv[1..]: a name in `flags` sets its bool, a name in `valued` takes the next
// argument (or the text after '='). Returns the first usage error or "".
std::string parseCommandLine(int argc, const char* const* argv,
                             const std::map<std::string, OptionSetter>& valued,
                             const std::map<std::string, bool*>& flags);

// A whole, finite number (strtod syntax).
bool parseNumber(const std::string& text, double* value);

}  // namespace banet::stereo
