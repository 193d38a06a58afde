#include "skein/framework/mpc/terms/tracking_term.hpp"

#include "skein/framework/error.hpp"

namespace skein {

TrackingTerm::TrackingTerm(std::string name, PositionSelector selector, Reference reference,
                           StepRange steps)
    : name_(std::move(name)),
      selector_(std::move(selector)),
      reference_(std::move(reference)),
      steps_(steps) {
  if (reference_.size() != selector_.size()) {
    throw Error(name_ + ": the reference has " + std::to_string(reference_.size()) +
                " components and the selector " + std::to_string(selector_.size()));
  }
}

std::string TrackingTerm::description() const {
  return "squared distance to the reference, q = " + std::to_string(steps_.first) + "..N" +
         (steps_.end_offset == 0 ? std::string() : "-" + std::to_string(steps_.end_offset));
}

}  // namespace skein
