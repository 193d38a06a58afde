#include "skein/framework/mpc/terms/consistency_term.hpp"

namespace skein {

ConsistencyTerm::ConsistencyTerm(std::string name, PositionSelector selector, StepRange steps)
    : name_(std::move(name)), selector_(std::move(selector)), steps_(steps) {}

std::string ConsistencyTerm::description() const {
  return "squared deviation from the agent's own step-(k-1) prediction";
}

}  // namespace skein
