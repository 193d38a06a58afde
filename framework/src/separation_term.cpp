#include "skein/framework/mpc/terms/separation_term.hpp"

#include <cmath>

#include "skein/framework/error.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"

namespace skein {

namespace {

std::string steps_text(const StepRange& steps) {
  return "q = " + std::to_string(steps.first) + "..N" +
         (steps.end_offset == 0 ? std::string() : "-" + std::to_string(steps.end_offset));
}

}  // namespace

SeparationTerm::SeparationTerm(std::string name, PositionSelector selector, Settings settings)
    : name_(std::move(name)), selector_(std::move(selector)), settings_(settings) {
  if (!(settings_.activation_distance_m > 0.0) || !std::isfinite(settings_.activation_distance_m)) {
    throw Error(name_ + ": the activation distance must be positive and finite (got " +
                number_text(settings_.activation_distance_m) + ")");
  }
}

std::string SeparationTerm::description() const {
  return std::string(settings_.penalty == SeparationPenalty::squared ? "squared" : "linear") +
         " intrusion into " + number_text(settings_.activation_distance_m) +
         " m of the neighbours' k-1 predictions, " +
         (settings_.sampling == SeparationSampling::intervals ? "closest approach per interval"
                                                              : "at the samples") +
         ", " + steps_text(settings_.steps);
}

SeparationConstraint::SeparationConstraint(std::string name, PositionSelector selector,
                                           Settings settings)
    : name_(std::move(name)), selector_(std::move(selector)), settings_(settings) {
  if (!(settings_.distance_m > 0.0) || !std::isfinite(settings_.distance_m)) {
    throw Error(name_ + ": the separation distance must be positive and finite (got " +
                number_text(settings_.distance_m) + ")");
  }
  if (!(settings_.tolerance_m > 0.0)) {
    throw Error(name_ + ": the tolerance must be positive (got " +
                number_text(settings_.tolerance_m) + ")");
  }
}

std::string SeparationConstraint::description() const {
  return "d >= " + number_text(settings_.distance_m) + " m to every neighbour's k-1 prediction, " +
         (settings_.sampling == SeparationSampling::intervals ? "closest approach per interval"
                                                              : "at the samples") +
         ", " + steps_text(settings_.steps);
}

std::string SeparationConstraint::label(int index, const Horizon& horizon,
                                        std::span<const NeighbourPrediction> neighbours) const {
  const int per = steps_per_neighbour(horizon);
  const auto& other = neighbours[static_cast<std::size_t>(index / per)];
  return "separation from agent " + std::to_string(other.agent_id) + " at k+" +
         std::to_string(settings_.steps.first + index % per);
}

}  // namespace skein
