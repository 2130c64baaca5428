// src/cli/commands.hpp — the list of subcommands (one line each; see command.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace basin::cli {
/// Adds every subcommand, built or planned, to the app.
void register_commands(CLI::App& app);
}  // namespace basin::cli
