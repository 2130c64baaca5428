// basin models — show learned model files.
//
//   basin models --show DIR            a table per grasp type
//   basin models --show DIR --json     {"types":[{"name":..., "examples":[{"contact_models":N,
//                                       "links":[...], "trajectories":N, ...}]}]}
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "basin/learn/grasp_model.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {

void add_models_command(CLI::App& app) {
  struct Options {
    std::string dir;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("models", "show learned model files (basin learn's output)");
  sub->add_option("--show", opt->dir, "folder holding models.json (or the file itself)")->required();
  sub->add_flag("--json", opt->json, "print a JSON summary instead of the table");
  sub->callback([opt] {
    const learn::GraspModels models = learn::load_models(models_file(opt->dir));
    std::cout << (opt->json ? learn::models_summary_json(models) : learn::models_table(models));
  });
}

}  // namespace basin::cli
