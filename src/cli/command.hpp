// src/cli/command.hpp — how the `basin` command's subcommands plug in.
//
// Each subcommand lives in its own file (cmd_<name>.cpp) and exposes one function that
// adds a CLI11 subcommand to the app and sets its callback. The CLI stays thin: parse,
// call the library, report. Exit codes: 0 success, 2 bad usage, 1 failure, with a
// one-line reason on stderr naming the file or value.
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace basin::cli {

/// Bad usage (a value out of range, an unknown name): exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A subcommand that exists in the design but is not built yet: exit 1.
class NotBuilt : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Adds a subcommand that explains it is not built yet and exits non-zero.
void add_planned_command(CLI::App& app, const std::string& name, const std::string& summary);

}  // namespace basin::cli
