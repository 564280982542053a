#include "cli/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace banet::cli {
namespace {

// CLI11's help with the tools' layout: the description (which starts with the usage
// lines), each option group, the footer.
class ToolHelp : public CLI::Formatter {
 public:
  std::string make_help(const CLI::App* app, std::string, CLI::AppFormatMode) const override {
    std::string text = app->get_description() + "\n";
    for (const std::string& group : app->get_groups()) {
      const auto options = app->get_options(
          [&group](const CLI::Option* o) { return o->get_group() == group && o->nonpositional(); });
      if (group.empty() || options.empty()) continue;  // group "": internal options
      text += "\n" + group + ":\n";
      for (const CLI::Option* o : options) text += make_option(o, false);
    }
    return text + "\n" + app->get_footer() + "\n";
  }
};

// CLI11 names the option first in an ArgumentMismatch: "--left: 1 required TEXT missing"
// (no value at the end of the line), "timings was given a disallowed flag override" (a
// flag given "=value").
std::string mismatchInOurWords(const CLI::App& app, const CLI::ArgumentMismatch& e) {
  std::string name = e.what();
  name = name.substr(0, name.find_first_of(": "));
  if (name.rfind('-', 0) != 0) name = "--" + name;
  const CLI::Option* option = app.get_option_no_throw(name);
  if (option == nullptr) return e.what();
  return name + (option->get_items_expected_max() == 0 ? " takes no value" : " needs a value");
}

}  // namespace

void configure(CLI::App& app, const std::string& description, const std::string& footer) {
  app.description(description);
  app.footer(footer);
  app.set_help_flag();  // CLI11's would throw mid-parse; the tools' -h/--help sets a field
  app.allow_extras();   // unknown arguments: parse() names the first
  app.option_defaults()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)
      ->disable_flag_override();  // "--quiet=1" is an error, not a value
  auto help = std::make_shared<ToolHelp>();
  help->column_width(29);
  app.formatter(help);
}

CLI::Option* addValue(CLI::App& app, const std::string& name, const std::string& value_name,
                      OptionSetter store, const std::string& help) {
  auto check = [name, store](const std::string& value) {
    // Thrown during the parse (trigger_on_parse): the first bad value on the line.
    if (const std::string error = store(value); !error.empty())
      throw CLI::ValidationError(name + " " + error + " (got '" + value + "')");
  };
  return app.add_option_function<std::string>(name, check, help)
      ->option_text(value_name)
      ->trigger_on_parse();
}

CLI::Option* addPath(CLI::App& app, const std::string& name, std::string* field,
                     const std::string& help, const std::string& value_name) {
  auto store = [field](const std::string& v) {
    *field = v;
    return v.empty() ? std::string("needs a non-empty path") : std::string();
  };
  return addValue(app, name, value_name, store, help);
}

std::string listOf(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

std::string parse(CLI::App& app, int argc, const char* const* argv) {
  std::string error;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ArgumentMismatch& e) {
    error = mismatchInOurWords(app, e);
  } catch (const CLI::ParseError& e) {
    error = e.what();
  }
  // An unknown argument was kept aside (allow_extras) before any error that stopped the
  // parse: it comes first on the line.
  const std::vector<std::string> unknown = app.remaining();
  if (unknown.empty()) return error;
  std::string arg = unknown.front();
  if (arg.rfind("--", 0) == 0) arg = arg.substr(0, arg.find('='));
  return "unknown argument '" + arg + "'";
}

bool parseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

}  // namespace banet::cli
