#include "stereo/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>

namespace banet::stereo {

bool parseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

std::string parseCommandLine(int argc, const char* const* argv,
                             const std::map<std::string, OptionSetter>& valued,
                             const std::map<std::string, bool*>& flags) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::optional<std::string> inline_value;
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    if (const auto flag = flags.find(arg); flag != flags.end()) {
      if (inline_value) return arg + " takes no value";
      *flag->second = true;
      continue;
    }
    const auto setter = valued.find(arg);
    if (setter == valued.end()) return "unknown argument '" + arg + "'";
    std::string value;
    if (inline_value)
      value = *inline_value;
    else if (i + 1 < argc)
      value = argv[++i];
    else
      return arg + " needs a value";
    if (const std::string error = setter->second(value); !error.empty())
      return arg + " " + error + " (got '" + value + "')";
  }
  return "";
}

}  // namespace banet::stereo
