#include "paper_figures.hpp"

#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "paper_results_json.hpp"

namespace skein::formation {

namespace {

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// The paper's name for a solver's figures: SHADE stands in for HHDE.
std::string paper_key(const std::string& solver) { return solver == "shade" ? "hhde" : solver; }

}  // namespace

std::vector<HeadlineMetric> formation_headline_metrics() {
  return {{"formation_time_s", "formed at (s)", 1}, {"final_summed_error_m", "final summed error (m)", 1}};
}

PublishedFigures paper_figures(int agent_count) {
  const nlohmann::json paper = nlohmann::json::parse(kPaperResultsJson);
  PublishedFigures figures;
  figures.heading = "The paper's figures";
  figures.source = "From `formation/data/paper-results.json` (" +
                   paper["source"].get<std::string>() +
                   "). shade stands in for HHDE, whose internals are unpublished.";
  const auto& table7 = paper["table7_computation_ms"];
  const auto& fleets = table7["fleet_sizes"];
  int fleet_index = -1;
  for (std::size_t i = 0; i < fleets.size(); ++i) {
    if (fleets[i].get<int>() == agent_count) fleet_index = static_cast<int>(i);
  }
  figures.columns = {"Fig. 9b iterations", "Fig. 11 below 30 m (s)",
                     fleet_index >= 0 ? "Table 7, " + std::to_string(agent_count) + " UAVs (ms)"
                                      : "Table 7: no entry for this fleet size"};
  const auto& fig9b = paper["fig9b_mean_iterations_to_best"];
  const auto& fig11 = paper["fig11_time_summed_error_below_30m_s"];
  for (const std::string solver : {"de", "pre-dmpc-de", "pso", "ga", "glpso", "shade"}) {
    const std::string key = paper_key(solver);
    std::string iterations = "~" + fixed(fig9b["other_baselines"].get<double>(), 0) + " (baselines)";
    if (key == "de") iterations = "~" + fixed(fig9b["de"].get<double>(), 0);
    if (key == "pre-dmpc-de") {
      iterations = "< " + fixed(fig9b["pre-dmpc-de_upper_bound"].get<double>(), 0);
    }
    const std::string formed = key == "pre-dmpc-de"
                                   ? fixed(fig11["pre-dmpc-de"].get<double>(), 1)
                                   : ">= " + fixed(fig11["others_at_least"].get<double>(), 0);
    std::string computation = "-";
    if (fleet_index >= 0 && table7.contains(key)) {
      computation = fixed(table7[key][static_cast<std::size_t>(fleet_index)].get<double>(), 0);
    }
    figures.by_solver[solver] = {iterations, formed, computation};
  }
  figures.notes = {
      "Table 7 does not say whether its times are per MPC step or per run; compare with "
      "the decision step (per step) and run (per run) columns above."};
  figures.iteration_claims = {{"pre-dmpc-de", "de", "16-30 %"}};
  return figures;
}

}  // namespace skein::formation
