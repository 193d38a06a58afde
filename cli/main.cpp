// skein: distributed model predictive control of multi-agent systems.
#include <exception>
#include <memory>
#include <string>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "processes.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/lanes/lane_math.hpp"
#include "skein/framework/version.hpp"
#ifdef SKEIN_WITH_MPI
#include "skein/mpi/mpi_transport.hpp"
#endif

int main(int argc, char** argv) {
  using namespace skein::cli;
  CLI::App app{"skein: distributed model predictive control for multi-agent systems"};
  app.require_subcommand(1);
  // The SIMD target the batches run on here: it sets the speed, never the results.
  const int lanes = skein::lanes::lane_count();
  app.set_version_flag(
      "--version",
      std::string("skein ") + skein::library_version() + "\nbatch evaluation: " +
          (lanes >= 4 ? std::to_string(lanes) + " SIMD lanes (" + skein::lanes::lane_target() + ")"
                      : "scalar (" + skein::lanes::lane_target() + " has no SIMD vectors)"));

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

  // Started by mpirun as one of several ranks: MPI starts here, and `skein run` shares
  // its run between the ranks. A rank that fails ends the job (the others would wait for
  // it forever), after saying why.
  const int world_size = launcher_world_size();
#ifdef SKEIN_WITH_MPI
  std::unique_ptr<skein::mpi::MpiSession> session;
  if (world_size != 1) {
    session = std::make_unique<skein::mpi::MpiSession>();
    if (session->size() > 1) processes() = {session->transport(), session->rank(), session->size()};
  }
  const auto fail = [&](int code) {
    if (session) {
      std::cerr.flush();
      session->abort(code);
    }
    return code;
  };
#else
  if (world_size > 1) {
    std::cerr << "skein: error: mpirun started " << world_size
              << " ranks, but this skein was built without MPI (SKEIN_WITH_MPI=OFF), so each "
                 "rank would run the whole scenario alone; rebuild with -DSKEIN_WITH_MPI=ON "
                 "(scripts/setup installs Open MPI and Boost.MPI) or run without mpirun\n";
    return exit_bad_input;
  }
  const auto fail = [](int code) { return code; };
#endif
  const std::string rank_tag =
      processes().shared() ? " (rank " + std::to_string(processes().rank) + " of " +
                                 std::to_string(processes().size) + ")"
                           : "";

  try {
    for (auto& [command, action] : commands) {
      if (!command->parsed()) continue;
      if (command->get_name() != "run") require_one_process(command->get_name());
      return action();
    }
  } catch (const skein::InputError& error) {
    // One write per message, so that the ranks' messages do not interleave.
    std::cerr << "skein" + rank_tag + ": error: " + error.what() + "\n" << std::flush;
    return fail(exit_bad_input);
  } catch (const std::exception& error) {
    std::cerr << "skein" + rank_tag + ": failed: " + error.what() + "\n" << std::flush;
    return fail(exit_failure);
  }
  return exit_bad_input;
}
