// src/cli/commands.hpp — the subcommands of `basin` (see command.hpp and CMakeLists.txt).
#pragma once

#include <CLI/CLI.hpp>

namespace basin::cli {

/// Adds every subcommand, built or planned, to the app.
void register_commands(CLI::App& app);

// One per subcommand, defined in cmd_<name>.cpp when that file exists.
void add_objects_command(CLI::App& app);
void add_sense_command(CLI::App& app);
void add_features_command(CLI::App& app);
void add_hand_command(CLI::App& app);
void add_demonstrate_command(CLI::App& app);
void add_learn_command(CLI::App& app);
void add_models_command(CLI::App& app);
void add_infer_command(CLI::App& app);
void add_execute_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);

}  // namespace basin::cli
