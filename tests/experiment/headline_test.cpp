// A run's headline (headline.hpp): a problem instance's own where it is a HeadlineSource
// and gives one, the closest approach of any two agents otherwise.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "outcome_support.hpp"
#include "skein/experiment/headline.hpp"

namespace skein {
namespace {

class PlainInstance : public ProblemInstance {
 public:
  std::vector<AgentSetup> agents() const override { return {}; }
  std::vector<Metric> metrics(const RunRecord&) const override { return {}; }
};

class InstanceWithHeadline final : public PlainInstance, public HeadlineSource {
 public:
  explicit InstanceWithHeadline(std::vector<HeadlineResult> headline)
      : headline_(std::move(headline)) {}
  std::vector<HeadlineResult> headline(const RunRecord&,
                                       const std::vector<Metric>& metrics) const override {
    auto out = headline_;
    for (auto& result : out) result.note = std::to_string(metrics.size()) + " metrics";
    return out;
  }

 private:
  std::vector<HeadlineResult> headline_;
};

TEST(RunHeadline, IsTheInstancesOwnWhereItSuppliesOne) {
  const RunOutcome outcome = testing::small_outcome();
  const InstanceWithHeadline instance({{.label = "formed at", .value = 12.5, .unit = "s"}});
  const auto headline = run_headline(instance, outcome.record, {{"a_m", 1.0, ""}});
  ASSERT_EQ(headline.size(), 1u);
  EXPECT_EQ(headline[0].label, "formed at");
  EXPECT_DOUBLE_EQ(headline[0].value, 12.5);
  EXPECT_EQ(headline[0].note, "1 metrics");  // it was handed the run's metrics
}

TEST(RunHeadline, IsTheClosestApproachWhereTheInstanceSuppliesNoneOrAnEmptyOne) {
  const RunOutcome outcome = testing::small_outcome();  // agents 4.9 m apart at the start
  for (const bool source : {false, true}) {
    const PlainInstance plain;
    const InstanceWithHeadline empty({});
    const ProblemInstance& instance = source ? static_cast<const ProblemInstance&>(empty) : plain;
    const auto headline = run_headline(instance, outcome.record, {});
    ASSERT_EQ(headline.size(), 1u) << source;
    EXPECT_EQ(headline[0].label, "closest approach of any two agents");
    EXPECT_NEAR(headline[0].value, 4.9, 1e-12);
    EXPECT_EQ(headline[0].unit, "m");
  }
}

}  // namespace
}  // namespace skein
