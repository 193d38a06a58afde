// The formation plugin at fleet scale: grid-based closest pairs and clearance tests equal
// the all-pairs scans they replace, the auction assignment against the Hungarian method,
// and the shapes' slots at 1000 and 10 000 wings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/metrics/closest_pair.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"
#include "skein/framework/loop/run_record.hpp"

namespace skein::formation {
namespace {

using ::testing::HasSubstr;

// The all-pairs scan closest_pair_per_tick used before the grid.
ClosestPair brute_closest(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& ids) {
  ClosestPair best{std::numeric_limits<double>::infinity()};
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    for (std::size_t j = i + 1; j < sorted.size(); ++j) {
      const double d = (points[sorted[i]] - points[sorted[j]]).norm();
      if (d < best.distance_m) best = {d, sorted[i], sorted[j]};
    }
  }
  return best;
}

bool brute_closer(const std::vector<Eigen::Vector3d>& points, double distance_m) {
  for (std::size_t a = 0; a < points.size(); ++a) {
    for (std::size_t b = a + 1; b < points.size(); ++b) {
      if ((points[a] - points[b]).norm() < distance_m) return true;
    }
  }
  return false;
}

// Point sets that stress the grid: uniform, clustered (cells with many points), on a
// lattice (exact ties at one spacing), with duplicates, flat (one altitude), and with
// a non-finite point.
std::vector<Eigen::Vector3d> points_for(int kind, int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-500.0, 500.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    switch (kind) {
      case 0: out.emplace_back(u(rng), u(rng), u(rng)); break;
      case 1: out.emplace_back(u(rng) * 1e-3 + (i % 3) * 400.0, u(rng) * 1e-3, 60.0); break;
      case 2: out.emplace_back(30.0 * (i % 7), 30.0 * ((i / 7) % 5), 30.0 * (i / 35)); break;
      case 3: out.emplace_back(std::round(u(rng) / 100.0) * 100.0, std::round(u(rng) / 100.0) * 100.0, 0.0); break;
      default: out.emplace_back(u(rng), u(rng), 60.0); break;
    }
  }
  if (kind == 4 && n > 2) out[1].x() = std::numeric_limits<double>::quiet_NaN();
  if (kind == 4 && n > 3) out[2].y() = std::numeric_limits<double>::infinity();
  return out;
}

TEST(ClosestPairGrid, EqualsTheAllPairsScanOverSeedsAndKinds) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    for (int kind = 0; kind < 5; ++kind) {
      for (const int n : {0, 1, 2, 3, 17, 200}) {
        const auto points = points_for(kind, n, rng);
        std::vector<int> ids(points.size());
        std::iota(ids.begin(), ids.end(), 0);
        if (seed % 2 == 0) std::shuffle(ids.begin(), ids.end(), rng);
        if (seed % 3 == 0 && !ids.empty()) ids.pop_back();  // a subset counted
        const ClosestPair grid = closest_pair_of(points, ids);
        const ClosestPair brute = brute_closest(points, ids);
        const std::string where = "seed " + std::to_string(seed) + " kind " +
                                  std::to_string(kind) + " n " + std::to_string(n);
        EXPECT_EQ(grid.distance_m, brute.distance_m) << where;
        EXPECT_EQ(grid.agent_a, brute.agent_a) << where;
        EXPECT_EQ(grid.agent_b, brute.agent_b) << where;
        // A hint, good or bad, does not change the answer.
        if (points.size() > 5) {
          const ClosestPair hinted = closest_pair_of(points, ids, {0.0, 3, 5});
          EXPECT_EQ(hinted.distance_m, brute.distance_m) << where;
          EXPECT_EQ(hinted.agent_a, brute.agent_a) << where;
        }
        std::vector<Eigen::Vector3d> counted;
        for (const int i : ids) counted.push_back(points[i]);
        for (const double d : {0.0, 1e-3, 29.999, 30.0, 30.001, 100.0, 1e4,
                               std::numeric_limits<double>::infinity()}) {
          EXPECT_EQ(any_pair_closer_than(points, ids, d), brute_closer(counted, d))
              << where << " d " << d;
        }
      }
    }
  }
}

RunRecord random_record(int agents, int ticks, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  std::normal_distribution<double> step(0.0, 8.0);
  RunRecord r;
  for (int a = 0; a < agents; ++a) r.agents.push_back({a, "a" + std::to_string(a), "", {}, {}});
  r.positions_m.resize(agents);
  for (auto& track : r.positions_m) track.push_back(Eigen::Vector3d(u(rng), u(rng), 60.0 + u(rng) / 30.0));
  r.times_s.push_back(0.0);
  for (int t = 1; t < ticks; ++t) {
    r.times_s.push_back(0.1 * t);
    for (auto& track : r.positions_m) {
      track.push_back(track.back() + Eigen::Vector3d(step(rng), step(rng), step(rng) / 4.0));
    }
  }
  return r;
}

TEST(ClosestPairGrid, RecordMetricsEqualTheAllPairsScans) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunRecord r = random_record(120, 40, seed);
    const auto per_tick = closest_pair_per_tick(r);
    const auto counted = [](int agent, int tick) { return (agent + tick) % 4 != 0; };
    const auto filtered = closest_pair_per_tick(r, counted);
    int close = 0;
    for (int t = 0; t < r.tick_count(); ++t) {
      std::vector<Eigen::Vector3d> points;
      std::vector<int> all, some;
      for (int a = 0; a < r.agent_count(); ++a) {
        points.push_back(r.positions_m[a][t]);
        all.push_back(a);
        if (counted(a, t)) some.push_back(a);
      }
      const ClosestPair brute = brute_closest(points, all);
      EXPECT_EQ(per_tick[t].distance_m, brute.distance_m) << "seed " << seed << " tick " << t;
      EXPECT_EQ(per_tick[t].agent_a, brute.agent_a);
      EXPECT_EQ(per_tick[t].agent_b, brute.agent_b);
      const ClosestPair brute_some = brute_closest(points, some);
      EXPECT_EQ(filtered[t].distance_m, brute_some.distance_m) << "seed " << seed << " tick " << t;
      EXPECT_EQ(filtered[t].agent_a, brute_some.agent_a);
      close += brute_closer(points, 6.0) ? 1 : 0;
    }
    EXPECT_EQ(ticks_closer_than(r, 6.0), close) << "seed " << seed;
    EXPECT_GT(close, 0) << "the test should see some close ticks";
  }
}

// random_starts as it was, with the all-pairs clearance test and the 10 000-draw cap.
std::vector<StartPose> brute_random_starts(int count, const RandomStartBox& box,
                                           const std::vector<Eigen::Vector3d>& fixed,
                                           std::uint64_t seed) {
  Random random(mix_seed(seed ^ 0x5354415254ULL));
  std::vector<Eigen::Vector3d> taken = fixed;
  std::vector<StartPose> poses;
  int draws = 0;
  while (static_cast<int>(poses.size()) < count) {
    if (++draws > 10000) throw InputError("cannot place");
    const Eigen::Vector3d p(random.uniform(box.x_m[0], box.x_m[1]),
                            random.uniform(box.y_m[0], box.y_m[1]),
                            random.uniform(box.h_m[0], box.h_m[1]));
    const double heading = random.uniform(box.heading_rad[0], box.heading_rad[1]);
    bool clear = true;
    for (const auto& other : taken) clear = clear && (p - other).norm() >= box.min_separation_m;
    if (!clear) continue;
    taken.push_back(p);
    poses.push_back({p, heading});
  }
  return poses;
}

TEST(RandomStartsGrid, SamePosesAsTheAllPairsTest) {
  RandomStartBox box;  // the table7 boxes: dense enough that many draws are rejected
  box.x_m = {-900.0, -50.0};
  box.y_m = {-1000.0, 1000.0};
  box.h_m = {55.0, 65.0};
  box.heading_rad = {-0.26, 0.26};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const int count : {4, 39, 400}) {
      const auto grid = random_starts(count, box, {{0.0, 0.0, 60.0}}, seed);
      const auto brute = brute_random_starts(count, box, {{0.0, 0.0, 60.0}}, seed);
      ASSERT_EQ(grid.size(), brute.size());
      for (std::size_t i = 0; i < grid.size(); ++i) {
        EXPECT_EQ(grid[i].position_m, brute[i].position_m) << "seed " << seed << " #" << i;
        EXPECT_EQ(grid[i].heading_rad, brute[i].heading_rad);
      }
    }
  }
}

TEST(RandomStartsGrid, TenThousandStartsKeepTheirSeparation) {
  RandomStartBox box;
  box.x_m = {-6000.0, -50.0};
  box.y_m = {-6000.0, 6000.0};
  box.h_m = {55.0, 65.0};
  const auto poses = random_starts(9999, box, {{0.0, 0.0, 60.0}}, 3);
  ASSERT_EQ(poses.size(), 9999u);
  std::vector<Eigen::Vector3d> points{{0.0, 0.0, 60.0}};
  for (const auto& p : poses) points.push_back(p.position_m);
  std::vector<int> ids(points.size());
  std::iota(ids.begin(), ids.end(), 0);
  EXPECT_GE(closest_pair_of(points, ids).distance_m, box.min_separation_m);
}

TEST(RandomStartsGrid, ABoxTooSmallFailsClearly) {
  RandomStartBox box;
  box.x_m = {-100.0, 0.0};
  box.y_m = {-100.0, 100.0};
  try {
    (void)random_starts(2000, box, {{0.0, 0.0, 60.0}}, 1);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cannot place 2000 vehicles 30 m apart in the "
                                        "random_start box; enlarge it or lower min_separation_m"));
  }
}

double assignment_cost(const std::vector<Eigen::Vector3d>& wings,
                       const std::vector<Eigen::Vector3d>& slots, const std::vector<int>& slot_of) {
  double sum = 0.0;
  for (std::size_t w = 0; w < wings.size(); ++w) sum += (wings[w] - slots[slot_of[w]]).squaredNorm();
  return sum;
}

void expect_permutation(const std::vector<int>& slot_of, std::size_t n) {
  ASSERT_EQ(slot_of.size(), n);
  std::vector<int> sorted = slot_of;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(sorted[i], static_cast<int>(i));
}

TEST(AuctionSlots, OneToOneAndWithinItsBoundOfTheHungarianLeastSum) {
  RandomStartBox box;
  box.x_m = {-900.0, -50.0};
  box.y_m = {-1000.0, 1000.0};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const int wings : {1, 2, 3, 9, 39, 150}) {
      for (const Shape shape : {Shape::gable, Shape::block, Shape::line_abreast}) {
        const auto poses = random_starts(wings, box, {{0.0, 0.0, 60.0}}, seed);
        std::vector<Eigen::Vector3d> offsets;
        for (const auto& p : poses) offsets.push_back(p.position_m - Eigen::Vector3d(0, 0, 60));
        const auto slots = make_slots(shape, wings, 50.0);
        const auto exact = hungarian_slots(offsets, slots);
        const auto auction = auction_slots(offsets, slots);
        expect_permutation(auction, slots.size());
        double largest = 0.0;
        for (const auto& o : offsets) {
          for (const auto& s : slots) largest = std::max(largest, (o - s).squaredNorm());
        }
        const double least = assignment_cost(offsets, slots, exact);
        const double got = assignment_cost(offsets, slots, auction);
        EXPECT_GE(got, least * (1.0 - 1e-12));
        // The documented bound, n * 1e-7 of the largest squared distance (with slack for
        // the sampled estimate of the largest).
        EXPECT_LE(got - least, 2.0 * wings * 1e-7 * largest + 1e-9)
            << "seed " << seed << " wings " << wings;
      }
    }
  }
}

TEST(AuctionSlots, AssignSlotsIsExactUpToTheLimit) {
  RandomStartBox box;
  box.x_m = {-900.0, -50.0};
  box.y_m = {-1000.0, 1000.0};
  const auto poses = random_starts(60, box, {{0.0, 0.0, 60.0}}, 7);
  std::vector<Eigen::Vector3d> offsets;
  for (const auto& p : poses) offsets.push_back(p.position_m);
  const auto slots = make_slots(Shape::gable, 60, 50.0);
  EXPECT_EQ(assign_slots(offsets, slots), hungarian_slots(offsets, slots));
}

// Bisection with small parts, so that the test is quick: one-to-one, deterministic,
// within 3 % of the auction's sum on the whole set, and what assign_slots gives above
// kAuctionLimit. Every part is assigned on its own, so a split that pairs the halves
// badly would show here as a sum far above the auction's.
TEST(BisectedSlots, OneToOneAndCloseToTheAuctionsSum) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const int wings : {1, 2, 7, 300, 1200}) {
      for (const Shape shape : {Shape::gable, Shape::block, Shape::line_abreast}) {
        RandomStartBox box;
        const double side = std::sqrt(std::max(wings, 40) / 40.0);
        box.x_m = {-900.0 * side, -50.0};
        box.y_m = {-1000.0 * side, 1000.0 * side};
        const auto poses = random_starts(wings, box, {{0.0, 0.0, 60.0}}, seed);
        std::vector<Eigen::Vector3d> offsets;
        for (const auto& p : poses) offsets.push_back(p.position_m - Eigen::Vector3d(0, 0, 60));
        const auto slots = make_slots(shape, wings, 50.0);
        const auto bisected = bisected_slots(offsets, slots, 100);
        expect_permutation(bisected, slots.size());
        EXPECT_EQ(bisected, bisected_slots(offsets, slots, 100));
        const double auction = assignment_cost(offsets, slots, auction_slots(offsets, slots));
        // Measured: at most 1.9 % above for gables, under 1 % for blocks and lines abreast.
        EXPECT_LE(assignment_cost(offsets, slots, bisected), 1.03 * auction + 1e-9)
            << "seed " << seed << " wings " << wings << " shape " << static_cast<int>(shape);
      }
    }
  }
}

TEST(BisectedSlots, AssignSlotsBisectsAboveTheAuctionLimit) {
  const int wings = static_cast<int>(kAuctionLimit) + 1;
  RandomStartBox box;
  box.x_m = {-9000.0, -50.0};
  box.y_m = {-8000.0, 8000.0};
  const auto poses = random_starts(wings, box, {{0.0, 0.0, 60.0}}, 3);
  std::vector<Eigen::Vector3d> offsets;
  for (const auto& p : poses) offsets.push_back(p.position_m);
  const auto slots = make_slots(Shape::block, wings, 50.0);
  EXPECT_EQ(assign_slots(offsets, slots), bisected_slots(offsets, slots));
}

TEST(AuctionSlots, RefusesNonFiniteCosts) {
  const std::vector<Eigen::Vector3d> wings{{1e300, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  const std::vector<Eigen::Vector3d> slots{{-1e300, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  EXPECT_THROW((void)auction_slots(wings, slots), InputError);
  EXPECT_THROW((void)hungarian_slots(wings, slots), InputError);
  EXPECT_THROW((void)bisected_slots(wings, slots), InputError);
}

// Every shape but circle keeps neighbours at least the spacing apart, and clear of the
// leader, at any size; block stays about sqrt(n) s on a side.
TEST(ShapesAtScale, SlotsDoNotOverlapAtOneAndTenThousandWings) {
  const double s = 30.0;
  for (const int wings : {1000, 10000}) {
    for (const auto& name : shape_names()) {
      const Shape shape = parse_shape(name);
      if (shape == Shape::circle) continue;  // a small-fleet shape: radius s
      auto points = make_slots(shape, wings, s);
      ASSERT_EQ(static_cast<int>(points.size()), wings) << name;
      points.emplace_back(0.0, 0.0, 0.0);  // the leader
      std::vector<int> ids(points.size());
      std::iota(ids.begin(), ids.end(), 0);
      EXPECT_GE(closest_pair_of(points, ids).distance_m, s - 1e-9) << name << " " << wings;
    }
    const auto block = make_slots(Shape::block, wings, s);
    double depth = 0.0, width = 0.0;
    for (const auto& p : block) {
      depth = std::max(depth, -p.x());
      width = std::max(width, 2.0 * std::abs(p.y()));
      EXPECT_LT(p.x(), 0.0);  // behind the leader
    }
    const double side = std::ceil(std::sqrt(static_cast<double>(wings)));
    EXPECT_LE(depth, side * s);
    EXPECT_LE(width, (side - 1) * s + 1e-9);
  }
  // The last row is centred on what is left: 5 wings in rows of 3 and 2.
  const auto five = make_slots(Shape::block, 5, 10.0);
  EXPECT_EQ(five[0], Eigen::Vector3d(-10, 10, 0));
  EXPECT_EQ(five[2], Eigen::Vector3d(-10, -10, 0));
  EXPECT_EQ(five[3], Eigen::Vector3d(-20, 5, 0));
  EXPECT_EQ(five[4], Eigen::Vector3d(-20, -5, 0));
}

}  // namespace
}  // namespace skein::formation
