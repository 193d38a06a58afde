// Agents moving between the processes of a shared run (LoopSettings::repartition_every_s):
// each takes its controller's state along (Controller::save_state), so a run in which
// agents move is still one process's run to the bit; an agent whose controller cannot
// move stays where it started; a controller that reads back less than it saved fails
// the run, naming itself.
#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/wire.hpp"
#include "test_model.hpp"
#include "thread_ranks.hpp"

namespace skein {
namespace {

// What a controller says about moving: all of its state, that it cannot move, or a
// state it reads back only in part.
enum class Carry { everything, cannot_move, short_read };

// Steers by its memory: its heading turns with the decisions it made and the words it
// heard so far, so that a copy restored with the wrong state flies somewhere else.
class Rememberer final : public Controller {
 public:
  Rememberer(std::shared_ptr<const Dynamics> dynamics, Carry carry)
      : dynamics_(std::move(dynamics)), carry_(carry) {}
  std::string name() const override { return "rememberer"; }
  double period_s() const override { return kDt_s; }
  std::optional<Horizon> prediction_horizon() const override { return Horizon{kSteps, kDt_s}; }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override {
    return plan(state, Eigen::Vector2d::Zero(), time_s);
  }
  ControlDecision decide(const ControlInput& input) override {
    ++decisions_;
    words_ += static_cast<long long>(input.heard.size());
    const double heading_rad = 0.7 * static_cast<double>(decisions_) + 0.01 * static_cast<double>(words_);
    Eigen::Vector2d acceleration(std::cos(heading_rad), std::sin(heading_rad));
    for (const NeighbourPrediction& heard : input.neighbours) {
      const Eigen::Vector2d away = input.state.head<2>() - heard.positions_m.col(0).head<2>();
      if (away.norm() > 1e-9 && away.norm() < 10.0) acceleration += away.normalized();
    }
    ControlDecision decision;
    decision.control = acceleration;
    decision.broadcast = plan(input.state, acceleration, input.time_s);
    return decision;
  }
  bool migrates() const override { return carry_ != Carry::cannot_move; }
  void save_state(wire::Writer& out) const override {
    out.put(decisions_);
    out.put(words_);
  }
  void restore_state(wire::Reader& in) override {
    decisions_ = in.get<int>();
    if (carry_ != Carry::short_read) words_ = in.get<long long>();
  }

 private:
  static constexpr int kSteps = 2;
  static constexpr double kDt_s = 0.5;
  Prediction plan(const Eigen::VectorXd& state, const Eigen::Vector2d& control, double time_s) const {
    return testing::held_acceleration_plan(*dynamics_, state, control, time_s, kSteps, kDt_s);
  }

  std::shared_ptr<const Dynamics> dynamics_;
  Carry carry_;
  int decisions_ = 0;
  long long words_ = 0;
};

// How the files hear each other: everyone, or within a range under lost and late
// messages and a dropout, where each rank steps and hears for its own agents alone (a
// local run, dmpc_loop.cpp).
enum class Hearing { everyone, within_range };

// Two files of 12 fly through each other along x, so that the partition's halves trade
// agents as they cross; the partition is redone every decision.
DmpcLoop crossing_files(Carry carry, std::shared_ptr<Transport> transport,
                        Hearing hearing = Hearing::everyone) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(2.0, 9.0);
  std::vector<Agent> agents;
  for (int i = 0; i < 24; ++i) {
    const double side = i < 12 ? -1.0 : 1.0;
    const Eigen::Vector4d start(side * 40.0, 6.0 * (i % 12) - 33.0, -side * 7.0, 0.0);
    agents.push_back({i, "r" + std::to_string(i), "rememberer", dynamics, start,
                      std::make_unique<Rememberer>(dynamics, carry)});
  }
  LoopSettings settings = testing::loop_settings(0.1, 12.0, 5, 1);
  settings.transport = std::move(transport);
  settings.repartition_every_s = 0.5;
  std::unique_ptr<Network> network;
  if (hearing == Hearing::within_range) {
    network = std::make_unique<RangeLimitedNetwork>(15.0);
    FaultSettings faults;
    faults.message_loss_probability = 0.2;
    faults.delay_steps = 1;
    faults.dropouts.push_back({"r5", 4.0, ""});
    std::vector<std::string> names;
    for (const Agent& agent : agents) names.push_back(agent.name);
    settings.faults = std::make_shared<FaultModel>(faults, 3, names,
                                                   std::vector<std::string>(agents.size(), "wing"));
  }
  return DmpcLoop(std::move(agents), std::move(network), settings);
}

// The run on `ranks` thread ranks; every rank's record must be the same, and rank 0's
// is returned. Errors are returned by rank instead.
struct SharedFlight {
  RunRecord record;
  std::vector<std::string> errors;
};

SharedFlight fly_shared(int ranks, Carry carry, Hearing hearing = Hearing::everyone) {
  testing::ThreadRanks group(ranks);
  std::vector<RunRecord> records(static_cast<std::size_t>(ranks));
  SharedFlight flight;
  flight.errors.resize(static_cast<std::size_t>(ranks));
  std::vector<std::thread> workers;
  for (int r = 0; r < ranks; ++r) {
    workers.emplace_back([&, r] {
      try {
        records[static_cast<std::size_t>(r)] =
            crossing_files(carry, group.transport(r), hearing).run();
      } catch (const Error& error) {
        flight.errors[static_cast<std::size_t>(r)] = error.what();
      }
    });
  }
  for (auto& worker : workers) worker.join();
  const bool failed = std::any_of(flight.errors.begin(), flight.errors.end(),
                                  [](const std::string& e) { return !e.empty(); });
  for (int r = 1; r < ranks && !failed; ++r) {
    EXPECT_TRUE(testing::part_of_run(records[0], records[static_cast<std::size_t>(r)]))
        << "rank " << r;
  }
  flight.record = std::move(records[0]);
  return flight;
}

TEST(Migration, AgentsTakeTheirControllersStateToTheirNewRank) {
  const RunRecord alone = crossing_files(Carry::everything, nullptr).run();
  EXPECT_EQ(alone.agents_moved, 0);
  for (const int ranks : {2, 3, 4}) {
    const SharedFlight shared = fly_shared(ranks, Carry::everything);
    EXPECT_TRUE(testing::same_run(shared.record, alone)) << ranks << " ranks";
    // The files cross: a good share of the fleet changes rank, some more than once.
    EXPECT_GE(shared.record.agents_moved, 12) << ranks << " ranks";
  }
}

// In a local run a moving agent also takes its state, the control it holds, its
// broadcasts and what it heard; the ranks it leaves and joins then learn of it as of
// any agent of their halo.
TEST(Migration, AgentsOfALocalRunTakeWhatTheyHeardToTheirNewRank) {
  const RunRecord alone = crossing_files(Carry::everything, nullptr, Hearing::within_range).run();
  EXPECT_GT(alone.messages_lost, 0);
  for (const int ranks : {2, 3, 4}) {
    const SharedFlight shared = fly_shared(ranks, Carry::everything, Hearing::within_range);
    EXPECT_TRUE(testing::same_run(shared.record, alone)) << ranks << " ranks";
    EXPECT_GE(shared.record.agents_moved, 12) << ranks << " ranks";
  }
}

TEST(Migration, AgentsWhoseControllersCannotMoveStayWhereTheyStarted) {
  const RunRecord alone = crossing_files(Carry::cannot_move, nullptr).run();
  const SharedFlight shared = fly_shared(3, Carry::cannot_move);
  EXPECT_TRUE(testing::same_run(shared.record, alone));
  EXPECT_EQ(shared.record.agents_moved, 0);
}

TEST(Migration, AControllerThatReadsBackLessThanItSavedFailsTheRun) {
  const SharedFlight shared = fly_shared(2, Carry::short_read);
  for (const std::string& error : shared.errors) {
    EXPECT_NE(error.find("the controller 'rememberer' of agent 'r"), std::string::npos) << error;
    EXPECT_NE(error.find("read back less state than it saved"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace skein
