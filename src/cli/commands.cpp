#include "commands.hpp"

#include "command.hpp"

namespace basin::cli {

void register_commands(CLI::App& app) {
  // Built subcommands are added by their own add_*_command(app) as they land.
  add_planned_command(app, "objects", "list the object catalogue; export an object's mesh");
  add_planned_command(app, "sense", "render one partial depth view of an object into a cloud");
  add_planned_command(app, "features", "surface features of a cloud to CSV");
  add_planned_command(app, "hand", "summary of the hand description; link poses at a motor position");
  add_planned_command(app, "demonstrate", "regenerate the demonstration set in simulation");
  add_planned_command(app, "learn", "demonstration set -> model files");
  add_planned_command(app, "models", "show learned model files");
  add_planned_command(app, "infer", "models + cloud -> ranked grasps (JSON)");
  add_planned_command(app, "execute", "simulate one grasp on an object -> verdict (JSON)");
  add_planned_command(app, "evaluate", "sense -> infer -> execute over objects -> success table");
  add_planned_command(app, "bench", "optimisers x objects x seeds on equal budgets");
  add_planned_command(app, "reproduce", "the paper's experiment end to end on the shipped data");
}

}  // namespace basin::cli
