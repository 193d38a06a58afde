#include "skein/framework/position_selector.hpp"

#include <algorithm>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

PositionSelector::PositionSelector(std::initializer_list<int> indices)
    : PositionSelector(std::vector<int>(indices)) {}

PositionSelector::PositionSelector(std::vector<int> indices) : indices_(std::move(indices)) {
  if (indices_.empty() || size() > max_components) {
    throw Error("a position selector picks 1 to " + std::to_string(max_components) +
                " state components, not " + std::to_string(indices_.size()));
  }
  for (std::size_t i = 0; i < indices_.size(); ++i) {
    if (indices_[i] < 0) {
      throw Error("a position selector's indices are >= 0 (got " + std::to_string(indices_[i]) +
                  ")");
    }
    if (std::find(indices_.begin(), indices_.begin() + static_cast<std::ptrdiff_t>(i),
                  indices_[i]) != indices_.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw Error("a position selector picks state component " + std::to_string(indices_[i]) +
                  " twice");
    }
  }
}

void PositionSelector::check(Eigen::Index state_rows, const char* term) const {
  for (const int index : indices_) {
    if (index >= state_rows) {
      throw Error(std::string(term) + ": state component " + std::to_string(index) +
                  " selected, but the state has " + std::to_string(state_rows) + " components");
    }
  }
}

}  // namespace skein
