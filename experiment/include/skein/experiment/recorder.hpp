#pragma once
// Recorder: writes a finished run to a run directory.
//
//   trajectories.csv   time_s, agent, name, then the state columns of its dynamics
//   controls.csv       time_s, agent, name, then the control held from that tick
//   solver_stats.csv   one row per controller decision: status, cost, iterations,
//                      iterations_to_best, evaluations, wall time, fallback
//   metrics.csv        the plugin's per-tick metrics, when it has any
//   step_times.csv     time_s, wall_time_s of each decision step that ran an optimiser
//   events.csv         time_s, agent, name, event: what controllers reported
//   summary.json       scenario, solver, seed, timing, separation, plugin metrics
//   scenario.yaml      the scenario exactly as run (overrides applied)
//   report.html        all of it on one page (report.hpp); figures once plotted
//
// Atomically (output_directory.hpp): everything is written to a sibling temporary
// directory that is renamed into place, so a reader never sees a half-written run, and a
// failure leaves nothing. An existing run directory at the target is replaced; anything
// else there is refused.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "skein/experiment/output_directory.hpp"
#include "skein/scenario/scenario_run.hpp"

namespace skein {

// check_output_directory for a run directory (marker summary.json).
void check_run_directory_target(const std::filesystem::path& directory);

// The files of a run directory, written into an existing directory. `command_line`
// (the command that reproduces the run, if known) is recorded in summary.json.
void write_run_files(const std::filesystem::path& directory, const RunOutcome& outcome,
                     const std::string& command_line);

// The summary.json document, as text.
std::string summary_json(const RunOutcome& outcome, const std::string& command_line);

void write_run_directory(const std::filesystem::path& directory, const RunOutcome& outcome,
                         const std::string& command_line);

}  // namespace skein
