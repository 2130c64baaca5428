// The configuration file of every subcommand: --config FILE read into the options the command
// line left unset, and the effective configuration written beside a run's outputs (config.hpp).
#include "config.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "basin/core/io.hpp"
#include "basin/core/version.hpp"
#include "command.hpp"

namespace basin::cli {
namespace {

constexpr const char* kConfigFlag = "--config";

/// Where a command writes its outputs: the option naming them, whether that is a folder, and
/// (if not null) the option that must be set for the command to write there at all.
struct OutputRule {
  const char* command;
  const char* flag;
  bool folder;
  const char* only_with;
};
// In order of preference: hand writes its configuration beside --out, or beside --export-mesh alone.
constexpr OutputRule kOutputs[] = {
    {"objects", "--out", false, "--export"}, {"sense", "--out", false, nullptr},
    {"features", "--out", false, nullptr},   {"hand", "--out", false, nullptr},
    {"hand", "--export-mesh", false, nullptr}, {"demonstrate", "--out", true, nullptr},
    {"learn", "--out", true, nullptr},       {"infer", "--out", false, nullptr},
    {"execute", "--out", false, nullptr},    {"evaluate", "--out", false, nullptr},
    {"bench", "--out", true, nullptr},       {"reproduce", "--out", true, nullptr},
};

bool is_flag(const CLI::Option& option) { return option.get_expected_min() == 0; }
bool is_list(const CLI::Option& option) { return option.get_expected_max() > 1; }

/// The options a configuration holds: every configurable one but --help and --config.
std::vector<CLI::Option*> configurable_options(CLI::App& sub) {
  std::vector<CLI::Option*> out;
  for (CLI::Option* option : sub.get_options([](const CLI::Option* o) { return o->get_configurable(); }))
    if (option != sub.get_help_ptr() && option != sub.get_config_ptr() && option->get_name() != kConfigFlag)
      out.push_back(option);
  return out;
}

/// The option's bound variable as CLI11 writes it (its default-string function), without
/// changing the default the help shows.
std::string bound_value(CLI::Option& option) {
  const std::string shown = option.get_default_str();
  option.capture_default_str();
  std::string now = option.get_default_str();
  option.default_str(shown);
  return now;
}

/// The option's effective value: what the command line or the file gave, else its bound
/// variable (a flag not given is false: basin's flags all default to off).
std::vector<std::string> current_values(CLI::Option& option) {
  if (option.count() > 0) return option.reduced_results();
  if (is_flag(option)) return {"false"};
  std::string text = bound_value(option);
  if (!is_list(option)) return {text};
  // a list's bound value reads "[a,b]"
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') text = text.substr(1, text.size() - 2);
  return split_list(text);
}

/// A TOML value of `option`'s kind; throws std::runtime_error for a text TOML and CLI11's
/// reader cannot both carry (a '#', a newline, or both kinds of quote).
std::string toml_value(const CLI::Option& option, const std::string& text) {
  if (is_flag(option)) return CLI::detail::to_flag_value(text) > 0 ? "true" : "false";
  const std::string kind = option.get_type_name();
  if (kind == "INT" || kind == "UINT" || kind == "FLOAT") return text;
  if (text.find_first_of("#\n") != std::string::npos ||
      (text.find('"') != std::string::npos && text.find('\'') != std::string::npos))
    throw std::runtime_error("the value of " + option.get_name() + " ('" + text +
                             "') holds a '#', a newline or both kinds of quote, which a configuration file cannot carry");
  // a literal string where a basic one would read a backslash or a quote as an escape
  const char quote = text.find_first_of("\"\\") != std::string::npos ? '\'' : '"';
  return quote + text + quote;
}

/// Significant digits of a number as C++'s default stream writes it ("0.0075": 2, "1.23457e+06": 6).
int significant_digits(const std::string& text) {
  std::string digits;
  for (char c : text.substr(0, text.find_first_of("eE")))
    if (c >= '0' && c <= '9') digits += c;
  const std::size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  const std::size_t last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

/// Every real option's default must survive CLI11's text form (6 significant digits).
void check_defaults_exact(CLI::App& sub) {
  for (CLI::Option* option : configurable_options(sub)) {
    if (option->get_type_name() != "FLOAT" || is_list(*option)) continue;
    const std::string text = bound_value(*option);
    if (significant_digits(text) >= 6)
      throw std::logic_error("basin " + sub.get_name() + " " + option->get_name() + ": its default '" + text +
                             "' may be rounded in a written configuration; give it at most 5 significant digits");
  }
}

/// The value a file's item gives `option`, checked by the option's own conversion.
void apply_item(CLI::Option& option, const CLI::ConfigItem& item) {
  if (is_flag(option)) {
    option.add_result(option.get_flag_value(item.name, CLI::ConfigTOML{}.to_flag(item)));
  } else if (is_list(option) && (item.inputs.empty() || (item.inputs.size() == 1 && item.inputs.front().empty()))) {
    // "[]": CLI11 takes no empty list, so the option keeps its default, which must be empty too
    if (bound_value(option) != "[]") throw CLI::ConversionError(option.get_name() + " cannot be emptied");
    return;
  } else {
    option.add_result(item.inputs);
  }
  option.run_callback();
}

/// Reads `path` into the options of `sub` the command line left unset.
void apply_config_file(CLI::App& sub, const std::string& path, ConfigOrigins* origins) {
  std::ifstream in(path);
  if (!in) throw UsageError(std::string(kConfigFlag) + ": cannot read the configuration file '" + path + "'");
  std::vector<CLI::ConfigItem> items;
  try {
    items = CLI::ConfigTOML{}.from_config(in);
  } catch (const CLI::Error& e) {
    throw UsageError(path + ": " + e.what());
  }
  std::set<std::string> seen;
  for (const CLI::ConfigItem& item : items) {
    if (!item.parents.empty() || item.name == "++" || item.name == "--")
      throw UsageError(path + ": sections are not read (one subcommand's keys, no [section]), got [" +
                       CLI::detail::join(item.parents, ".") + "]");
    CLI::Option* option = sub.get_option_no_throw("--" + item.name);
    if (option == nullptr || option->get_name() == kConfigFlag || option == sub.get_help_ptr() ||
        !option->get_configurable())
      throw UsageError(path + ": unknown key '" + item.name + "' (basin " + sub.get_name() + " has no --" + item.name +
                       "; see basin " + sub.get_name() + " --help)");
    if (!seen.insert(item.name).second) throw UsageError(path + ": key '" + item.name + "' is given twice");
    if (option->count() > 0) continue;  // the command line overrides the file
    try {
      apply_item(*option, item);
    } catch (const CLI::Error& e) {
      throw UsageError(path + ": key '" + item.name + "': " + e.what());
    }
    origins->set(option->get_name(), path);
  }
}

const OutputRule* output_rule(CLI::App& sub) {
  for (const OutputRule& rule : kOutputs) {
    if (sub.get_name() != rule.command) continue;
    if (rule.only_with != nullptr && current_values(*sub.get_option(rule.only_with)).front().empty()) continue;
    const std::vector<std::string> out = current_values(*sub.get_option(rule.flag));
    if (!out.empty() && !out.front().empty()) return &rule;
  }
  return nullptr;
}

std::string config_help(const std::string& command) {
  std::string where = "it writes no outputs, so no configuration";
  for (const OutputRule& rule : kOutputs)
    if (command == rule.command) {
      where = std::string("every run writes its own beside its outputs, ") +
              (rule.folder ? "OUT/config.toml" : "OUT.config.toml");
      break;
    }
  return "read options from this TOML file of key = value lines, keys the long options without dashes "
         "(seeds-per-type = 300); the command line overrides it; " +
         where + ", which repeats the run (docs/architecture.md, 'Configuration files')";
}

}  // namespace

std::string ConfigOrigins::of(const std::string& message) const {
  for (std::size_t at = message.find("--"); at != std::string::npos; at = message.find("--", at + 2)) {
    std::size_t end = at + 2;
    while (end < message.size() && (std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '-')) ++end;
    const auto it = file_of_.find(message.substr(at, end - at));
    if (it != file_of_.end()) return " (" + it->second + ", key '" + it->first.substr(2) + "')";
  }
  return "";
}

std::shared_ptr<const ConfigOrigins> add_config_options(CLI::App& app) {
  auto origins = std::make_shared<ConfigOrigins>();
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    check_defaults_exact(*sub);
    sub->add_option_function<std::string>(
           kConfigFlag, [sub, origins](const std::string& path) { apply_config_file(*sub, path, origins.get()); },
           config_help(sub->get_name()))
        ->configurable(false);
  }
  return origins;
}

std::string effective_config(CLI::App& sub) {
  std::string text = "# basin " + sub.get_name() + " (basin " + kVersion +
                     "): the effective configuration of a run, every option's value.\n"
                     "# `basin " + sub.get_name() + " --config FILE` repeats it; flags on the command line override its keys.\n";
  for (CLI::Option* option : configurable_options(sub)) {
    const std::vector<std::string> values = current_values(*option);
    std::string value;
    if (is_list(*option)) {
      for (const std::string& v : values) value += (value.empty() ? "" : ", ") + toml_value(*option, v);
      value = "[" + value + "]";
    } else {
      value = toml_value(*option, values.empty() ? std::string() : values.back());
    }
    text += option->get_single_name() + " = " + value + "\n";
  }
  return text;
}

std::string effective_config_path(CLI::App& sub) {
  const OutputRule* rule = output_rule(sub);
  if (rule == nullptr) return "";
  const std::string out = current_values(*sub.get_option(rule->flag)).front();
  std::error_code ec;
  if (rule->folder) return std::filesystem::is_directory(out, ec) ? out + "/config.toml" : "";
  return std::filesystem::is_regular_file(out, ec) ? out + ".config.toml" : "";
}

void write_effective_config(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands()) {
    const std::string path = effective_config_path(*sub);
    if (!path.empty()) write_file_atomic(path, effective_config(*sub));
  }
}

}  // namespace basin::cli
