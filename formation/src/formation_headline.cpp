#include "formation_headline.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <variant>

#include "formation_metrics.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

namespace {

// Whole metres from 100 m on, else tenths.
int metre_digits(double distance_m) { return std::abs(distance_m) >= 100.0 ? 0 : 1; }

std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string metres(double distance_m) { return fixed(distance_m, metre_digits(distance_m)) + " m"; }

// The run's metrics by name: those it lacks (another kind of run, an older plugin) are
// absent, not zero.
class MetricsByName {
 public:
  explicit MetricsByName(const std::vector<Metric>& metrics) : metrics_(metrics) {}
  std::optional<double> operator[](const std::string& name) const {
    for (const Metric& metric : metrics_) {
      if (metric.name == name) return metric.value;
    }
    return std::nullopt;
  }

 private:
  const std::vector<Metric>& metrics_;
};

class Headline {
 public:
  Headline(const Config& config, const RunRecord& record, const std::vector<Metric>& metrics)
      : config_(config), metrics_(metrics) {
    if (!record.times_s.empty()) run_s_ = record.times_s.back() - record.times_s.front();
    if (record.times_s.size() > 1) tick_s_ = record.times_s[1] - record.times_s[0];
  }

  std::vector<HeadlineResult> results() {
    if (std::holds_alternative<Mission>(config_.phase)) {
      assembly_end();
      stable();
      closest_pair("closest airborne pair", "no two vehicles were airborne together");
      leader_at_the_end();
    } else {
      formed();
      add({.label = "largest wing error at the end", .unit = "m"}, "final_max_wing_error_m");
      closest_pair("closest pair", "fewer than two vehicles");
    }
    return std::move(out_);
  }

 private:
  // Adds `item` with the value of `metric`, if the run has it (false if not); distances
  // in whole metres from 100 m on, else tenths.
  bool add(HeadlineResult item, const std::string& metric) {
    const std::optional<double> value = metrics_[metric];
    if (!value) return false;
    item.value = *value;
    if (item.unit == "m") item.digits = metre_digits(*value);
    item.metric = metric;
    out_.push_back(std::move(item));
    return true;
  }

  std::string in_the_run() const { return "in the run's " + number_text(run_s_) + " s"; }

  void stable() {
    const StableCriterion& stable = config_.mission()->stable;
    const bool reported = add({.label = "formation stable at",
                               .unit = "s",
                               .if_null = "never " + in_the_run(),
                               .note = "every wing within " + number_text(stable.tolerance_m) +
                                       " m of its slot for " + number_text(stable.hold_s) + " s"},
                              "stable_time_s");
    if (!reported || std::isnan(out_.back().value)) return;
    add({.label = "leader's distance from take-off then", .unit = "m"}, "stable_distance_m");
    const std::optional<double> ticks_out = metrics_["ticks_out_of_tolerance_after_stable"];
    std::string held;
    if (ticks_out && !std::isnan(*ticks_out)) {
      const std::string tolerance = number_text(stable.tolerance_m) + " m";
      held = *ticks_out == 0.0
                 ? "it held: every wing within " + tolerance + " to the end"
                 : "it did not hold: a wing " + tolerance + " or more off at " +
                       fixed(*ticks_out, 0) + " ticks (" + fixed(*ticks_out * tick_s_, 1) + " s)";
    }
    add({.label = "largest wing error after that", .unit = "m", .note = held},
        "max_wing_error_after_stable_m");
  }

  void assembly_end() {
    const bool orbit = config_.mission()->assembly == AssemblyMode::circle;
    add({.label = orbit ? "formation left the orbit at" : "last vehicle handed over to DMPC at",
         .unit = "s",
         .if_null = "never " + in_the_run(),
         .note = orbit ? "together; DMPC then flies the wings to their slots"
                       : "each at the assembly altitude; DMPC then flies the wings to their slots"},
        "assembly_end_time_s");
  }

  void formed() {
    add({.label = "formation formed at",
         .unit = "s",
         .if_null = "never " + in_the_run(),
         .note = "summed wing error below " + number_text(config_.formation_threshold_m) +
                 " m from then on"},
        "formation_time_s");
  }

  void closest_pair(const std::string& label, const std::string& if_null) {
    const std::optional<double> closest_m = metrics_["min_separation_m"];
    const std::optional<double> below = metrics_["ticks_below_D"];
    std::string note;
    if (closest_m && !std::isnan(*closest_m) && below) {
      const std::string d =
          "the collision radius D, " + number_text(config_.collision_radius_m) + " m";
      note = *below == 0.0 ? "never closer than " + d
                           : "closer than " + d + ", at " + fixed(*below, 0) + " ticks";
    }
    add({.label = label, .unit = "m", .if_null = if_null, .note = note}, "min_separation_m");
  }

  void leader_at_the_end() {
    const std::optional<double> arrival_s = metrics_["leader_arrival_time_s"];
    const std::optional<double> to_go_m = metrics_["leader_distance_to_destination_m"];
    const bool arrived = arrival_s && !std::isnan(*arrival_s);
    std::string note;
    if (arrived)
      note = "within " + number_text(kArrivalRadiusM) + " m" +
             (to_go_m ? "; " + metres(*to_go_m) + " from it at the end" : "");
    add({.label = "leader at the destination",
         .unit = "s",
         .if_null =
             "not reached " + in_the_run() + (to_go_m ? ", " + metres(*to_go_m) + " to go" : ""),
         .note = note},
        "leader_arrival_time_s");
    add({.label = "leader's heading at the end",
         .unit = "°",
         .note = "off the bearing to the destination"},
        "leader_heading_error_deg");
  }

  const Config& config_;
  MetricsByName metrics_;
  double run_s_ = 0.0;
  double tick_s_ = 0.0;
  std::vector<HeadlineResult> out_;
};

}  // namespace

std::vector<HeadlineResult> formation_headline(const Config& config, const RunRecord& record,
                                               const std::vector<Metric>& metrics) {
  if (std::holds_alternative<Assembly>(config.phase)) return {};
  return Headline(config, record, metrics).results();
}

}  // namespace skein::formation
