// basin — the command-line front end. See `basin --help`.
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "basin/core/error.hpp"
#include "basin/core/version.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "config.hpp"

namespace basin::cli {

void add_planned_command(CLI::App& app, const std::string& name, const std::string& summary) {
  CLI::App* sub = app.add_subcommand(name, summary + " [not built yet]");
  sub->allow_extras();
  sub->callback([name] {
    throw NotBuilt("'basin " + name + "' is not built yet in basin " + std::string(kVersion) +
                   "; see README.md for what works today");
  });
}

}  // namespace basin::cli

int main(int argc, char** argv) {
  using namespace basin::cli;
  CLI::App app{"basin: learning and inference of dexterous grasps for underactuated hands\n"
               "(Kopicki et al., 'Learning and Inference of Dexterous Grasps for Novel Objects "
               "with Underactuated Hands')",
               "basin"};
  app.set_version_flag("--version", std::string("basin ") + basin::kVersion);
  app.require_subcommand(0, 1);
  register_commands(app);
  std::shared_ptr<const ConfigOrigins> from_file;  // the options a --config file set
  try {
    from_file = add_config_options(app);  // --config FILE on every subcommand
  } catch (const std::exception& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return 1;
  }
  // Name an unknown subcommand plainly (CLI11 would only say that arguments were not expected).
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) known |= (sub->get_name() == argv[1]);
    if (!known) {
      std::cerr << "basin: unknown subcommand '" << argv[1] << "' (see basin --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::cerr << "basin: a subcommand is required (see basin --help)\n";
      return 2;
    }
    write_effective_config(app);  // beside the outputs of the run that just ended
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version (code 0) or the parse error
    return code == 0 ? 0 : 2;
  } catch (const UsageError& e) {
    std::cerr << "basin: " << e.what() << from_file->of(e.what()) << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "basin: " << e.what() << from_file->of(e.what()) << "\n";
    return 2;
  } catch (const NotBuilt& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return 1;
  } catch (const basin::FileError& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "basin: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
