// The command-line grammar of banet_stereo, banet_eval and banet_bench, on CLI11:
// "--name value", "--name=value" and bare flags; the last of a repeated option wins; each
// value is checked where it stands, and the usage errors keep the tools' wording
// ("--scale needs a number in (0, 8] (got '9')", docs/cli.md).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace banet::cli {

// Stores a value; returns "" or what is wrong with it ("needs a number > 0").
using OptionSetter = std::function<std::string(const std::string&)>;

// Sets `app` up for the grammar above, with a help of `description`, the option groups
// (CLI::App::option_defaults()->group) and `footer`. The tools add their own --help flag.
void configure(CLI::App& app, const std::string& description, const std::string& footer);

// "--name VALUE_NAME" (as the help shows it): a value `store` refuses is the usage error
// "--name <what store says> (got 'value')".
CLI::Option* addValue(CLI::App& app, const std::string& name, const std::string& value_name,
                      OptionSetter store, const std::string& help);

// A non-empty path into `field`.
CLI::Option* addPath(CLI::App& app, const std::string& name, std::string* field,
                     const std::string& help, const std::string& value_name = "PATH");

// "a, b or c".
std::string listOf(const std::vector<std::string>& names);

// One of `choices` into `field`; the usage error lists them ("needs auto, fma or mad").
template <typename T>
CLI::Option* addChoice(CLI::App& app, const std::string& name, T* field,
                       const std::vector<std::pair<std::string, T>>& choices,
                       const std::string& help) {
  std::vector<std::string> names;
  for (const auto& choice : choices) names.push_back(choice.first);
  const std::string needs = "needs " + listOf(names);
  std::string value_name;
  for (const std::string& n : names) value_name += (value_name.empty() ? "" : "|") + n;
  auto store = [field, choices, needs](const std::string& v) {
    for (const auto& [text, value] : choices)
      if (v == text) {
        *field = value;
        return std::string();
      }
    return needs;
  };
  return addValue(app, name, value_name, store, help);
}

// Parses argv into the options' fields; returns "" or the first usage error.
std::string parse(CLI::App& app, int argc, const char* const* argv);

// A whole, finite number (strtod syntax).
bool parseNumber(const std::string& text, double* value);

}  // namespace banet::cli
