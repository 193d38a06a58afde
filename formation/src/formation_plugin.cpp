#include "skein/formation/formation_plugin.hpp"

#include <algorithm>

#include "formation_headline.hpp"
#include "formation_keys.hpp"
#include "formation_metrics.hpp"
#include "formation_setup.hpp"
#include "paper_figures.hpp"
#include "takeover_report.hpp"

namespace skein::formation {

namespace {

class FormationInstance final : public ProblemInstance, public HeadlineSource {
 public:
  explicit FormationInstance(Config config)
      : config_(std::make_shared<const Config>(std::move(config))) {
    if (const MissionSettings* mission = config_->mission()) {
      mission_ = std::make_shared<const MissionSettings>(*mission);
    }
  }

  std::vector<AgentSetup> agents() const override { return make_agents(config_, mission_); }
  std::vector<Metric> metrics(const RunRecord& record) const override {
    return formation_metrics(*config_, record);
  }
  MetricTable step_metrics(const RunRecord& record) const override {
    return formation_step_metrics(*config_, record);
  }
  std::vector<std::string> warnings(const RunRecord& record) const override {
    return formation_warnings(*config_, record);
  }
  std::vector<HeadlineResult> headline(const RunRecord& record,
                                       const std::vector<Metric>& metrics) const override {
    return formation_headline(*config_, record, metrics);
  }
  // D is the collision radius (the metrics' "ticks below D"); the floor min_altitude_m.
  SafetyDefaults safety_defaults() const override {
    return {config_->collision_radius_m, config_->min_altitude_m, PositionSelector{0, 1, 2}};
  }

 private:
  // Shared with the takeover's costs (one copy: 17 MB at 100 000 vehicles).
  std::shared_ptr<const Config> config_;
  // Shared by every vehicle's mission controller.
  std::shared_ptr<const MissionSettings> mission_;
};

class FormationPlugin final : public ProblemPlugin, public PublishedFiguresSource {
 public:
  std::string name() const override { return "formation"; }
  std::string summary() const override {
    return "fixed-wing UAVs reconfiguring into a formation behind a leader heading for a "
           "destination (Bian, Sun & Sun 2019, eq. 3-10)";
  }
  std::vector<ScenarioKey> keys() const override { return describe_keys<FormationKeys>(); }
  std::vector<CostTermInfo> cost_terms() const override {
    Config sample;
    sample.destination_m = Eigen::Vector2d::Zero();
    sample.leader_altitude_m = 0.0;
    auto terms = describe_cost(*wing_cost(sample, Vehicle{}, Eigen::Vector3d::Zero()));
    // The wings carry every term but the leader's altitude hold.
    for (auto& term : describe_cost(*leader_cost(sample, Vehicle{}))) {
      const bool listed = std::any_of(terms.begin(), terms.end(),
                                      [&](const CostTermInfo& t) { return t.name == term.name; });
      if (!listed) terms.push_back(std::move(term));
    }
    return terms;
  }
  std::unique_ptr<ProblemInstance> build(const ScenarioNode& problem,
                                         const PluginContext& context) const override {
    const auto keys = read_keys<FormationKeys>(problem);
    return std::make_unique<FormationInstance>(make_config(keys, problem, context));
  }
  std::vector<HeadlineMetric> headline_metrics() const override {
    return formation_headline_metrics();
  }
  PublishedFigures published_figures(int agent_count) const override {
    return paper_figures(agent_count);
  }
};

}  // namespace

std::shared_ptr<const ProblemPlugin> make_formation_plugin() {
  return std::make_shared<FormationPlugin>();
}

}  // namespace skein::formation
