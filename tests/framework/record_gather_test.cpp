// Records sharded by owner: each process of a shared run records only its own agents'
// decisions and samples (at the ticks it owns them), and process 0 gathers them at the
// end, in rounds, into the record one process keeps (exchange.hpp).
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "exchange.hpp"
#include "skein/framework/random.hpp"
#include "thread_ranks.hpp"

namespace skein {
namespace {

// A whole record of random samples, and who owned each agent at each tick.
struct Sharded {
  RunRecord whole;
  std::vector<std::vector<int>> owner;  // [agent][tick]
};

Eigen::VectorXd random_vector(Random& random, int size) {
  Eigen::VectorXd v(size);
  for (int k = 0; k < size; ++k) v[k] = random.uniform(-1e3, 1e3);
  return v;
}

Sharded random_record(Random& random, int processes) {
  Sharded s;
  const int agents = 1 + static_cast<int>(random.index(12));
  const int ticks = 1 + static_cast<int>(random.index(30));
  for (int t = 0; t < ticks; ++t) s.whole.times_s.push_back(0.1 * t);
  for (int i = 0; i < agents; ++i) {
    const int state_dim = 1 + static_cast<int>(random.index(4));
    const int control_dim = static_cast<int>(random.index(3));  // 0: an agent without controls
    Track states(state_dim);
    Track controls(control_dim);
    PositionTrack positions;
    std::vector<int> owner;
    int at = static_cast<int>(random.index(processes));
    for (int t = 0; t < ticks; ++t) {
      // Ownership changes now and then, as a repartition moves an agent.
      if (random.index(4) == 0) at = static_cast<int>(random.index(processes));
      owner.push_back(at);
      states.push_back(random_vector(random, state_dim));
      controls.push_back(random_vector(random, control_dim));
      positions.push_back(random_vector(random, 3));
    }
    s.whole.states.push_back(std::move(states));
    s.whole.controls.push_back(std::move(controls));
    s.whole.positions_m.push_back(std::move(positions));
    s.owner.push_back(std::move(owner));
  }
  return s;
}

// What process `p` recorded of it: its agents' samples at its ticks, and those ticks.
RunRecord part_of(const Sharded& s, int p, std::vector<std::vector<TickRun>>& runs) {
  RunRecord part;
  part.times_s = s.whole.times_s;
  runs.assign(s.whole.states.size(), {});
  for (std::size_t i = 0; i < s.whole.states.size(); ++i) {
    part.states.emplace_back(s.whole.states[i].dim());
    part.controls.emplace_back(s.whole.controls[i].dim());
    part.positions_m.emplace_back();
    for (int t = 0; t < s.whole.tick_count(); ++t) {
      if (s.owner[i][static_cast<std::size_t>(t)] != p) continue;
      part.states[i].push_back(s.whole.states[i][t]);
      part.controls[i].push_back(s.whole.controls[i][t]);
      part.positions_m[i].push_back(s.whole.positions_m[i][t]);
      if (!runs[i].empty() && runs[i].back().first + runs[i].back().count == t) {
        ++runs[i].back().count;
      } else {
        runs[i].push_back({t, 1});
      }
    }
  }
  return part;
}

TEST(GatherTracks, ProcessZeroHoldsEveryTrackWholeAndTheOthersNone) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Random random(seed);
    const int processes = 1 + static_cast<int>(random.index(4));
    const Sharded s = random_record(random, processes);
    // 1 byte: a round per agent; 200: a few agents a round; the default: one round.
    const std::size_t round_bytes =
        std::vector<std::size_t>{1, 200, gather_round_bytes}[random.index(3)];
    testing::ThreadRanks ranks(processes);
    std::vector<RunRecord> parts(static_cast<std::size_t>(processes));
    std::vector<std::thread> threads;
    for (int p = 0; p < processes; ++p) {
      threads.emplace_back([&, p] {
        std::vector<std::vector<TickRun>> runs;
        RunRecord& part = parts[static_cast<std::size_t>(p)];
        part = part_of(s, p, runs);
        auto transport = ranks.transport(p);
        gather_tracks(*transport, runs, part, round_bytes);
      });
    }
    for (auto& t : threads) t.join();
    const std::string what = "seed " + std::to_string(seed) + ", " + std::to_string(processes) +
                             " processes, rounds of " + std::to_string(round_bytes) + " bytes";
    EXPECT_EQ(parts[0].states, s.whole.states) << what;
    EXPECT_EQ(parts[0].controls, s.whole.controls) << what;
    EXPECT_EQ(parts[0].positions_m, s.whole.positions_m) << what;
    for (int p = 1; p < processes; ++p) {
      for (std::size_t i = 0; i < s.whole.states.size(); ++i) {
        const RunRecord& part = parts[static_cast<std::size_t>(p)];
        EXPECT_TRUE(part.states[i].empty() && part.controls[i].empty() &&
                    part.positions_m[i].empty())
            << what << ": process " << p << " kept agent " << i << "'s samples";
        // An emptied track keeps its vector size, as every track of the agent has.
        EXPECT_EQ(part.states[i].dim(), s.whole.states[i].dim()) << what;
      }
    }
  }
}

TEST(GatherDecisions, ProcessZeroMergesEveryRecordInOrderWhateverTheRounds) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    Random random(seed);
    const int processes = 1 + static_cast<int>(random.index(4));
    // Records at places 0..count-1, each drawn to a process, with an event of some size
    // so that rounds of 200 bytes hold a few.
    const int count = static_cast<int>(random.index(60));
    std::vector<std::vector<long long>> orders(static_cast<std::size_t>(processes));
    std::vector<RunRecord> parts(static_cast<std::size_t>(processes));
    for (int place = 0; place < count; ++place) {
      const auto p = static_cast<std::size_t>(random.index(processes));
      DecisionRecord d;
      d.agent_id = place;
      d.events.push_back(std::string(random.index(100), 'e'));
      parts[p].decisions.push_back(std::move(d));
      orders[p].push_back(place);
    }
    const std::size_t round_bytes =
        std::vector<std::size_t>{1, 200, gather_round_bytes}[random.index(3)];
    testing::ThreadRanks ranks(processes);
    std::vector<std::thread> threads;
    for (int p = 0; p < processes; ++p) {
      threads.emplace_back([&, p] {
        auto transport = ranks.transport(p);
        gather_decisions(*transport, orders[static_cast<std::size_t>(p)],
                         parts[static_cast<std::size_t>(p)], round_bytes);
      });
    }
    for (auto& t : threads) t.join();
    const std::string what = "seed " + std::to_string(seed) + ", " + std::to_string(processes) +
                             " processes, rounds of " + std::to_string(round_bytes) + " bytes";
    ASSERT_EQ(static_cast<int>(parts[0].decisions.size()), count) << what;
    for (int place = 0; place < count; ++place) {
      EXPECT_EQ(parts[0].decisions[static_cast<std::size_t>(place)].agent_id, place) << what;
    }
    EXPECT_TRUE(parts[0].holds_whole_run) << what;
    for (int p = 1; p < processes; ++p) {
      EXPECT_FALSE(parts[static_cast<std::size_t>(p)].holds_whole_run) << what;
      // It keeps its own.
      EXPECT_EQ(parts[static_cast<std::size_t>(p)].decisions.size(),
                orders[static_cast<std::size_t>(p)].size())
          << what;
    }
  }
}

}  // namespace
}  // namespace skein
