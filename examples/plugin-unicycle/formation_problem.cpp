#include "formation_problem.hpp"

#include "formation_config.hpp"
#include "formation_cost.hpp"
#include "formation_metrics.hpp"
#include "unicycle.hpp"

namespace unicycle {

namespace {

class FormationInstance final : public skein::ProblemInstance, public skein::HeadlineSource {
 public:
  explicit FormationInstance(FormationConfig config) : config_(std::move(config)) {}

  std::vector<skein::AgentSetup> agents() const override {
    const auto dynamics =
        std::make_shared<Unicycle>(config_.max_speed_mps, config_.max_turn_rate_rps);
    std::vector<skein::AgentSetup> out;
    for (const Robot& robot : config_.robots) {
      skein::AgentSetup agent;
      agent.name = robot.name;
      agent.role = "robot";
      agent.dynamics = dynamics;
      agent.initial_state = robot.start;
      agent.cost = robot_cost(config_, robot);
      out.push_back(std::move(agent));
    }
    return out;
  }

  std::vector<skein::Metric> metrics(const skein::RunRecord& record) const override {
    return formation_metrics(record, config_);
  }
  skein::MetricTable step_metrics(const skein::RunRecord& record) const override {
    return formation_step_metrics(record, config_);
  }
  std::vector<skein::HeadlineResult> headline(
      const skein::RunRecord& /*record*/,
      const std::vector<skein::Metric>& metrics) const override {
    return formation_headline(metrics, config_);
  }

 private:
  FormationConfig config_;
};

class FormationProblem final : public skein::ProblemPlugin {
 public:
  std::string name() const override { return "unicycle"; }
  std::string summary() const override {
    return "ground robots (unicycles) holding a regular polygon around a moving point";
  }
  std::vector<skein::ScenarioKey> keys() const override { return formation_keys(); }
  std::vector<skein::CostTermInfo> cost_terms() const override {
    FormationConfig config;
    config.robots.push_back({});
    return skein::describe_cost(*robot_cost(config, config.robots.front()));
  }
  std::unique_ptr<skein::ProblemInstance> build(const skein::ScenarioNode& problem,
                                                const skein::PluginContext&) const override {
    return std::make_unique<FormationInstance>(read_formation_config(problem));
  }
};

}  // namespace

std::shared_ptr<const skein::ProblemPlugin> make_formation_problem() {
  return std::make_shared<FormationProblem>();
}

}  // namespace unicycle
