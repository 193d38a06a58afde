#include "skein/framework/mpc/terms/effort_term.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

EffortTerm::EffortTerm(std::string name, Eigen::VectorXd weights)
    : name_(std::move(name)), weights_(std::move(weights)) {
  for (Eigen::Index i = 0; i < weights_.size(); ++i) {
    if (!(weights_[i] >= 0.0) || !std::isfinite(weights_[i])) {
      throw Error(name_ + ": weights must be finite and >= 0 (got " + number_text(weights_[i]) +
                  ")");
    }
  }
}

std::string EffortTerm::description() const {
  return weights_.size() == 0 ? "sum of squared controls" : "weighted sum of squared controls";
}

void EffortTerm::throw_size_mismatch(Eigen::Index controls) const {
  throw Error(name_ + ": " + std::to_string(weights_.size()) + " weights for " +
              std::to_string(controls) + " controls");
}

}  // namespace skein
