#include "skein/framework/mpc/terms/terminal_term.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

TerminalTerm::TerminalTerm(std::string name, PositionSelector selector, Reference target,
                           Eigen::VectorXd weights)
    : name_(std::move(name)),
      selector_(std::move(selector)),
      target_(std::move(target)),
      weights_(std::move(weights)) {
  if (target_.size() != selector_.size()) {
    throw Error(name_ + ": the target has " + std::to_string(target_.size()) +
                " components and the selector " + std::to_string(selector_.size()));
  }
  if (weights_.size() != 0 && weights_.size() != selector_.size()) {
    throw Error(name_ + ": " + std::to_string(weights_.size()) + " weights for " +
                std::to_string(selector_.size()) + " selected components");
  }
  for (Eigen::Index i = 0; i < weights_.size(); ++i) {
    if (!(weights_[i] >= 0.0) || !std::isfinite(weights_[i])) {
      throw Error(name_ + ": weights must be finite and >= 0 (got " + number_text(weights_[i]) +
                  ")");
    }
  }
}

std::string TerminalTerm::description() const {
  return weights_.size() == 0 ? "squared distance to the target at k+N"
                              : "weighted squared distance to the target at k+N";
}

}  // namespace skein
