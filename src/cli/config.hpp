// src/cli/config.hpp — the configuration file of every subcommand, read and written.
//
// Every subcommand takes --config FILE: a TOML file (CLI11's reader) of `key = value` lines, one
// per option, the key being the long option's name without its dashes (seeds-per-type = 300,
// selection = "per-type", ablations = true, types = ["rim", "pinch"]), with no sections. A flag
// given on the command line overrides the file's key. A file that cannot be read, a section, an
// unknown key, a key given twice or a value the option refuses is a one-line error naming the file
// and the key (exit 2).
//
// Every run that writes outputs writes its effective configuration beside them, atomically: every
// option's value (defaults included) in that format, so that `basin <cmd> --config THAT_FILE`
// repeats the run. A command whose --out is a folder (demonstrate, learn, bench, reproduce) writes
// OUT/config.toml; one whose --out is a file (objects --export, sense, features, hand, infer,
// execute, evaluate) writes OUT.config.toml beside it (hand with --export-mesh alone: beside the
// mesh). Paths in the file are as they were given, relative to the working directory of the run.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

namespace basin::cli {

/// The options a --config file set, so that an error the command raises later about one of them
/// (a value out of range, checked after parsing) names the file and the key too.
class ConfigOrigins {
 public:
  /// Option `flag` ("--seed") took its value from the file `path`.
  void set(const std::string& flag, const std::string& path) { file_of_[flag] = path; }
  /// " (FILE, key 'k')" for the first option --k named in `message` that a file set; else "".
  std::string of(const std::string& message) const;

 private:
  std::map<std::string, std::string> file_of_;
};

/// Adds --config FILE to every subcommand of `app` (after their own options are added); the
/// returned record fills as files are read. Throws std::logic_error if an option's default does
/// not survive CLI11's text form (6 significant digits): a written configuration would not repeat
/// the run.
std::shared_ptr<const ConfigOrigins> add_config_options(CLI::App& app);

/// The effective configuration of `sub` after its run, as TOML text (see above).
std::string effective_config(CLI::App& sub);

/// Where `sub`'s effective configuration goes (OUT/config.toml or OUT.config.toml); "" if the
/// run wrote no output there (the output is missing, or the command writes none).
std::string effective_config_path(CLI::App& sub);

/// Writes the effective configuration of the subcommand of `app` that ran, if it wrote outputs.
void write_effective_config(CLI::App& app);

}  // namespace basin::cli
