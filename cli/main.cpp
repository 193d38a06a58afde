// skein: distributed model predictive control of multi-agent systems.
#include <exception>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/version.hpp"

int main(int argc, char** argv) {
  using namespace skein::cli;
  CLI::App app{"skein: distributed model predictive control for multi-agent systems"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("skein ") + skein::library_version());

  std::vector<std::pair<CLI::App*, Action>> commands;
  const auto add = [&](Action action) {
    commands.emplace_back(app.get_subcommands({}).back(), std::move(action));
  };
  add(add_run_command(app));
  add(add_compare_command(app));
  add(add_compare_problems_command(app));
  add(add_solvers_command(app));
  add(add_plugins_command(app));
  add(add_plot_command(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& done) {
    return app.exit(done);  // --help, --version
  } catch (const CLI::ParseError& error) {
    std::cerr << "skein: error: " << error.what() << "\n"
              << "run 'skein --help' for the commands and their options\n";
    return exit_bad_input;
  }

  try {
    for (auto& [command, action] : commands) {
      if (command->parsed()) return action();
    }
  } catch (const skein::InputError& error) {
    std::cerr << "skein: error: " << error.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& error) {
    std::cerr << "skein: failed: " << error.what() << "\n";
    return exit_failure;
  }
  return exit_bad_input;
}
