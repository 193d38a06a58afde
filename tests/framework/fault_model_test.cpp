// The fault model: counter-based draws that repeat for a seed whatever the order of the
// queries, loss and failure frequencies that match their probabilities, dropouts by
// name, and the `faults:` keys with errors that name file:line and the key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/framework/loop/fault_model.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

using testing::error_of;

const std::vector<std::string> kNames{"uav1", "uav2", "uav3", "uav4"};
const std::vector<std::string> kRoles{"leader", "wing", "wing", "wing"};

FaultModel model(FaultSettings settings, std::uint64_t seed = 7) {
  return FaultModel(std::move(settings), seed, kNames, kRoles);
}

FaultSettings with_loss(double p) {
  FaultSettings settings;
  settings.message_loss_probability = p;
  return settings;
}

FaultSettings with_failures(double p) {
  FaultSettings settings;
  settings.solver_failure_probability = p;
  return settings;
}

// Every (sender, receiver, round) draw of a 4-agent run over `rounds`, in sender-major
// order.
std::vector<bool> loss_draws(const FaultModel& faults, int rounds) {
  std::vector<bool> out;
  for (int s = 0; s < 4; ++s) {
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < rounds; ++k) out.push_back(faults.lost(s, r, k));
    }
  }
  return out;
}

// --- draws ----------------------------------------------------------------------

TEST(FaultModel, TheSameSeedGivesTheSameDrawsAndAnotherSeedOthers) {
  const std::vector<bool> first = loss_draws(model(with_loss(0.3), 7), 200);
  EXPECT_EQ(first, loss_draws(model(with_loss(0.3), 7), 200));
  const std::vector<bool> other = loss_draws(model(with_loss(0.3), 8), 200);
  long long differ = 0;
  for (std::size_t i = 0; i < first.size(); ++i) differ += first[i] != other[i];
  // Independent draws at p = 0.3 differ with probability 2 * 0.3 * 0.7 = 0.42.
  EXPECT_NEAR(static_cast<double>(differ) / static_cast<double>(first.size()), 0.42, 0.05);
}

TEST(FaultModel, ADrawDoesNotDependOnTheOrderOfQueries) {
  const FaultModel faults = model(with_loss(0.5));
  const std::vector<bool> forward = loss_draws(faults, 50);
  // The same draws asked round-major and backwards, after unrelated queries.
  for (int k = 0; k < 1000; ++k) (void)faults.lost(3, 1, 10'000 + k);
  for (int k = 49; k >= 0; --k) {
    for (int r = 3; r >= 0; --r) {
      for (int s = 3; s >= 0; --s) {
        EXPECT_EQ(faults.lost(s, r, k), forward[static_cast<std::size_t>((s * 4 + r) * 50 + k)]);
      }
    }
  }
  // A copy, as another thread's, draws the same.
  const FaultModel copy = faults;
  EXPECT_EQ(loss_draws(copy, 50), forward);
}

TEST(FaultModel, ADirectionOfALinkIsDrawnOnItsOwn) {
  const FaultModel faults = model(with_loss(0.5));
  int same = 0;
  constexpr int rounds = 20000;
  for (int k = 0; k < rounds; ++k) same += faults.lost(0, 1, k) == faults.lost(1, 0, k);
  // Independent: they agree half the time (3 sigma = 3 * sqrt(0.25 / n)).
  EXPECT_NEAR(same / double(rounds), 0.5, 3.0 * std::sqrt(0.25 / rounds));
}

TEST(FaultModel, LossFrequencyMatchesTheProbabilityWithinThreeSigma) {
  for (double p : {0.01, 0.1, 0.3, 0.5, 0.9}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const FaultModel faults = model(with_loss(p), seed);
      constexpr long long draws = 100000;
      long long lost = 0;
      for (long long k = 0; k < draws; ++k) {
        lost += faults.lost(static_cast<int>(k % 4), static_cast<int>((k / 4) % 4), k / 16);
      }
      const double sigma = std::sqrt(p * (1.0 - p) / draws);
      EXPECT_NEAR(static_cast<double>(lost) / draws, p, 3.0 * sigma)
          << "p " << p << " seed " << seed;
    }
  }
}

TEST(FaultModel, ProbabilityZeroNeverLosesAndOneAlwaysLoses) {
  const FaultModel never = model(with_loss(0.0));
  const FaultModel always = model(with_loss(1.0));
  const FaultModel never_fails = model(with_failures(0.0));
  const FaultModel always_fails = model(with_failures(1.0));
  for (long long k = 0; k < 20000; ++k) {
    const int s = static_cast<int>(k % 4);
    const int r = static_cast<int>((k / 4) % 4);
    ASSERT_FALSE(never.lost(s, r, k));
    ASSERT_TRUE(always.lost(s, r, k));
    ASSERT_FALSE(never_fails.solver_fails(s, k));
    ASSERT_TRUE(always_fails.solver_fails(s, k));
  }
}

TEST(FaultModel, SolverFailuresMatchTheirProbabilityOnAStreamApartFromLoss) {
  FaultSettings settings;
  settings.message_loss_probability = 0.5;
  settings.solver_failure_probability = 0.5;
  const FaultModel faults = model(settings);
  constexpr long long draws = 100000;
  long long failed = 0;
  long long agree = 0;
  for (long long k = 0; k < draws; ++k) {
    const int agent = static_cast<int>(k % 4);
    const long long step = k / 4;
    const bool fails = faults.solver_fails(agent, step);
    failed += fails;
    // The loss draw with the same numbers in the same places: unrelated.
    agree += fails == faults.lost(agent, static_cast<int>(step), 0);
  }
  const double sigma = std::sqrt(0.25 / draws);
  EXPECT_NEAR(static_cast<double>(failed) / draws, 0.5, 3.0 * sigma);
  EXPECT_NEAR(static_cast<double>(agree) / draws, 0.5, 3.0 * sigma);

  // Switching loss on or changing it leaves the failure draws where they were.
  FaultSettings failures_only = with_failures(0.5);
  const FaultModel alone = model(failures_only);
  for (long long step = 0; step < 2000; ++step) {
    for (int agent = 0; agent < 4; ++agent) {
      ASSERT_EQ(alone.solver_fails(agent, step), faults.solver_fails(agent, step));
    }
  }
}

TEST(FaultModel, SolverFailuresAndLossOfTheSameIndicesAreUncorrelated) {
  FaultSettings settings;
  settings.message_loss_probability = 0.3;
  settings.solver_failure_probability = 0.3;
  const FaultModel faults = model(settings);
  // lost(a, b, 0) and solver_fails(a, b) hash the same counters on different streams.
  constexpr int n = 300;
  long long both = 0;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) both += faults.lost(a, b, 0) && faults.solver_fails(a, b);
  }
  const double draws = double(n) * n;
  const double p_both = 0.09;
  EXPECT_NEAR(both / draws, p_both, 3.0 * std::sqrt(p_both * (1.0 - p_both) / draws));
}

// --- dropouts and leader loss ---------------------------------------------------

TEST(FaultModel, DropoutsAreFoundByNameAndTakeEffectAtTheirTime) {
  FaultSettings settings;
  settings.dropouts = {{"uav3", 20.0, ""}, {"uav2", 0.0, ""}};
  const FaultModel faults = model(settings);
  EXPECT_TRUE(faults.any());
  EXPECT_FALSE(faults.dropout_time_s(0).has_value());
  ASSERT_TRUE(faults.dropout_time_s(2).has_value());
  EXPECT_DOUBLE_EQ(*faults.dropout_time_s(2), 20.0);
  EXPECT_DOUBLE_EQ(*faults.dropout_time_s(1), 0.0);
  EXPECT_FALSE(faults.dropped(2, 19.5));
  EXPECT_TRUE(faults.dropped(2, 20.0));
  EXPECT_TRUE(faults.dropped(2, 80.0));
  EXPECT_TRUE(faults.dropped(1, 0.0));
  EXPECT_FALSE(faults.dropped(0, 1e6));
  EXPECT_FALSE(faults.dropped(3, 1e6));

  // Tick times are tick * period: at a 0.3 s period tick 18 is 5.3999999999999995 s, and
  // a dropout at 5.4 s takes effect there, not one tick later.
  FaultSettings at_tick;
  at_tick.dropouts = {{"uav4", 5.4, ""}};
  const double tick_time_s = 18 * 0.3;
  ASSERT_LT(tick_time_s, 5.4);
  EXPECT_TRUE(model(at_tick).dropped(3, tick_time_s));
  EXPECT_FALSE(model(at_tick).dropped(3, 17 * 0.3));
  EXPECT_FALSE(faults.dropped(2, 19.9));
}

TEST(FaultModel, LeaderLossDropsTheLeaderAtTheEarlierOfItsTimes) {
  FaultSettings settings;
  settings.leader_loss_s = 30.0;
  const FaultModel lost_leader = model(settings);
  EXPECT_TRUE(lost_leader.any());
  ASSERT_TRUE(lost_leader.leader().has_value());
  EXPECT_EQ(*lost_leader.leader(), 0);
  EXPECT_DOUBLE_EQ(*lost_leader.dropout_time_s(0), 30.0);
  EXPECT_FALSE(lost_leader.dropped(0, 29.0));
  EXPECT_TRUE(lost_leader.dropped(0, 30.0));
  EXPECT_FALSE(lost_leader.dropout_time_s(1).has_value());

  settings.dropouts = {{"uav1", 12.0, ""}};
  EXPECT_DOUBLE_EQ(*model(settings).dropout_time_s(0), 12.0);
  settings.dropouts = {{"uav1", 45.0, ""}};
  EXPECT_DOUBLE_EQ(*model(settings).dropout_time_s(0), 30.0);
}

TEST(FaultModel, NoFaultsByDefault) {
  const FaultModel faults = model(FaultSettings{});
  EXPECT_FALSE(faults.any());
  EXPECT_EQ(faults.delay_steps(), 0);
  for (int agent = 0; agent < 4; ++agent) {
    EXPECT_FALSE(faults.dropout_time_s(agent).has_value());
    EXPECT_FALSE(faults.dropped(agent, 1e6));
  }
  FaultSettings delayed;
  delayed.delay_steps = 3;
  EXPECT_TRUE(model(delayed).any());
  EXPECT_EQ(model(delayed).delay_steps(), 3);
}

TEST(FaultModel, AnUnknownAgentIsAnErrorListingTheValidNames) {
  FaultSettings settings;
  settings.dropouts = {{"uav9", 5.0, ""}};
  EXPECT_EQ(error_of([&] { model(settings); }),
            "faults.dropouts: unknown agent 'uav9'; valid: uav1, uav2, uav3, uav4");
}

TEST(FaultModel, AnAgentDroppingOutTwiceIsAnError) {
  FaultSettings settings;
  settings.dropouts = {{"uav2", 5.0, ""}, {"uav2", 8.0, ""}};
  EXPECT_EQ(error_of([&] { model(settings); }),
            "faults.dropouts: agent 'uav2' drops out twice (at 5 s and 8 s); give it once");
}

TEST(FaultModel, LeaderLossWithoutOneLeaderIsAnError) {
  FaultSettings settings;
  settings.leader_loss_s = 10.0;
  EXPECT_THAT(error_of([&] {
                FaultModel(settings, 1, {"r1", "r2"}, {"robot", "robot"});
              }),
              HasSubstr("faults.leader_loss_s: a leader loss needs exactly one agent with the "
                        "role 'leader'; this run has none"));
  EXPECT_THAT(error_of([&] {
                FaultModel(settings, 1, {"a", "b"}, {"leader", "leader"});
              }),
              HasSubstr("this run has 2 (a, b)"));
}

}  // namespace
}  // namespace skein
