// Hearing through the reach index (reach_index.hpp): on a network that bounds how far a
// broadcast carries, the loop asks only about the pairs near each receiver and those it
// heard before, and must hear exactly what asking every pair hears.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "reach_index.hpp"
#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/loop/fault_model.hpp"
#include "skein/framework/loop/network.hpp"
#include "test_model.hpp"

namespace skein {
namespace {

TEST(ReachIndex, FindsEveryPointWithinReachAmongRandomClouds) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> coordinate(-300.0, 300.0);
    const double reach_m = 5.0 + static_cast<double>(seed);
    std::vector<Eigen::Vector3d> points(400);
    for (auto& p : points) p = {coordinate(random), coordinate(random), 0.1 * coordinate(random)};
    ReachIndex index(reach_m);
    index.rebuild(points);
    std::vector<int> near;
    for (std::size_t i = 0; i < points.size(); ++i) {
      near.clear();
      index.near(points[i], near);
      std::sort(near.begin(), near.end());
      for (std::size_t j = 0; j < points.size(); ++j) {
        if ((points[j] - points[i]).norm() > reach_m) continue;
        EXPECT_TRUE(std::binary_search(near.begin(), near.end(), static_cast<int>(j)))
            << "seed " << seed << ": point " << j << " within reach of " << i << " not found";
      }
    }
  }
}

TEST(ReachIndex, PositionsTooFarOutForTheGridMakeEveryoneNear) {
  ReachIndex index(1e-3);
  index.rebuild({{0, 0, 0}, {1e14, 0, 0}, {5, 5, 5}});
  std::vector<int> near;
  index.near({0, 0, 0}, near);
  EXPECT_EQ(near, (std::vector<int>{0, 1, 2}));
}

// The range-limited network as a user's own network would be: the same answers, with no
// reach declared, so the loop asks it about every pair.
class AskEveryPair final : public Network {
 public:
  explicit AskEveryPair(double range_m) : range_(range_m) {}
  std::string describe() const override { return "every pair asked"; }
  bool delivers(int sender, int receiver, const Eigen::Vector3d& sender_position_m,
                const Eigen::Vector3d& receiver_position_m) const override {
    return range_.delivers(sender, receiver, sender_position_m, receiver_position_m);
  }

 private:
  RangeLimitedNetwork range_;
};

// Wanders on seeded random accelerations and steers a little away from what it hears, so
// that any difference in who heard what changes the flight; records every word heard.
class Wanderer final : public Controller {
 public:
  Wanderer(std::shared_ptr<const Dynamics> dynamics, double period_s)
      : dynamics_(std::move(dynamics)), period_s_(period_s) {}
  std::string name() const override { return "wanderer"; }
  double period_s() const override { return period_s_; }
  // Every wanderer plans in steps of 0.5 s, whatever its period, so any can read any.
  std::optional<Horizon> prediction_horizon() const override { return Horizon{kSteps, kDt_s}; }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override {
    return rollout(state, Eigen::Vector2d::Zero(), time_s, -1);
  }
  ControlDecision decide(const ControlInput& input) override {
    words.push_back(input.heard);
    std::mt19937_64 random(input.seed);
    std::uniform_real_distribution<double> push(-1.0, 1.0);
    Eigen::Vector2d acceleration(push(random), push(random));
    for (const NeighbourPrediction& heard : input.neighbours) {
      const Eigen::Vector2d away = input.state.head<2>() - heard.positions_m.col(0).head<2>();
      if (away.norm() > 1e-9) acceleration += 0.3 * away.normalized();
    }
    ControlDecision decision;
    decision.control = acceleration;
    decision.broadcast = rollout(input.state, acceleration, input.time_s, input.step);
    return decision;
  }

  std::vector<std::vector<NeighbourWord>> words;

 private:
  static constexpr int kSteps = 3;
  static constexpr double kDt_s = 0.5;
  Prediction rollout(const Eigen::VectorXd& state, const Eigen::Vector2d& control, double time_s,
                     int step) const {
    Prediction p = testing::held_acceleration_plan(*dynamics_, state, control, time_s, kSteps, kDt_s);
    p.mode = step;
    return p;
  }
  std::shared_ptr<const Dynamics> dynamics_;
  double period_s_;
};

struct WandererRun {
  RunRecord record;
  std::vector<std::vector<std::vector<NeighbourWord>>> words;  // [agent][decision]
};

// 60 wanderers in a 240 m square at up to 8 m/s, a third deciding every 1 s and the rest
// every 0.5 s, on a 30 m network: pairs come into range, leave it and come back.
WandererRun fly_wanderers(std::unique_ptr<Network> network, std::uint64_t seed,
                        const FaultSettings& faults) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(2.0, 8.0);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> where(-120.0, 120.0);
  std::uniform_real_distribution<double> speed(-6.0, 6.0);
  std::vector<Agent> agents;
  std::vector<Wanderer*> wanderers;
  std::vector<std::string> names;
  for (int i = 0; i < 60; ++i) {
    auto controller = std::make_unique<Wanderer>(dynamics, i % 3 == 0 ? 1.0 : 0.5);
    wanderers.push_back(controller.get());
    names.push_back("d" + std::to_string(i));
    const Eigen::Vector4d start(where(random), where(random), speed(random), speed(random));
    agents.push_back({i, names.back(), "wanderer", dynamics, start, std::move(controller)});
  }
  LoopSettings settings = testing::loop_settings(0.1, 12.0, seed, 1);
  settings.faults = std::make_shared<FaultModel>(faults, seed, names,
                                                 std::vector<std::string>(60, "wanderer"));
  DmpcLoop loop(std::move(agents), std::move(network), settings);
  WandererRun run;
  run.record = loop.run();
  for (const Wanderer* d : wanderers) run.words.push_back(d->words);
  return run;
}

bool same_words(const std::vector<NeighbourWord>& a, const std::vector<NeighbourWord>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
    return x.agent_id == y.agent_id && x.mode == y.mode && x.age_s == y.age_s;
  });
}

void expect_heard_as_every_pair(const FaultSettings& faults, const std::string& what) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const WandererRun indexed = fly_wanderers(std::make_unique<RangeLimitedNetwork>(30.0), seed, faults);
    const WandererRun asked = fly_wanderers(std::make_unique<AskEveryPair>(30.0), seed, faults);
    EXPECT_TRUE(testing::same_run(indexed.record, asked.record)) << what << ", seed " << seed;
    ASSERT_EQ(indexed.words.size(), asked.words.size());
    for (std::size_t i = 0; i < indexed.words.size(); ++i) {
      ASSERT_EQ(indexed.words[i].size(), asked.words[i].size()) << what << ", agent " << i;
      for (std::size_t k = 0; k < indexed.words[i].size(); ++k) {
        EXPECT_TRUE(same_words(indexed.words[i][k], asked.words[i][k]))
            << what << ", seed " << seed << ": agent " << i << " at its decision " << k;
      }
    }
    // The fleet is spread out: most pairs never hear each other, and some that did
    // were out of range later (their words grew older than a round).
    long long pairs = 0;
    for (const auto& heard : indexed.record.heard_ever) pairs += static_cast<long long>(heard.size());
    EXPECT_LT(pairs, 60 * 59 / 4) << what << ", seed " << seed;
    EXPECT_GT(pairs, 60) << what << ", seed " << seed;
    EXPECT_GT(indexed.record.messages_lost, indexed.record.messages_delivered);
  }
}

TEST(Hearing, ThroughTheReachIndexIsWhatAskingEveryPairHears) {
  expect_heard_as_every_pair({}, "no faults");
}

TEST(Hearing, ThroughTheReachIndexIsExactUnderLossDelayAndDropouts) {
  FaultSettings faults;
  faults.message_loss_probability = 0.3;
  faults.delay_steps = 1;
  faults.dropouts = {{"d4", 3.0, ""}, {"d17", 6.5, ""}};
  expect_heard_as_every_pair(faults, "lossy");
}

TEST(Hearing, WordsOfSendersOutOfRangeGrowOlder) {
  const WandererRun run = fly_wanderers(std::make_unique<RangeLimitedNetwork>(30.0), 3, {});
  bool stale = false;
  for (const auto& decisions : run.words) {
    for (const auto& words : decisions) {
      for (const NeighbourWord& word : words) stale = stale || word.age_s > 1.0 + 1e-9;
    }
  }
  EXPECT_TRUE(stale) << "no sender left a receiver's range in this run";
}

}  // namespace
}  // namespace skein
