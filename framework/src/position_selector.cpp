#include "skein/framework/mpc/position_selector.hpp"

#include <algorithm>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

PositionSelector::PositionSelector(std::initializer_list<int> indices)
    : PositionSelector(std::vector<int>(indices)) {}

PositionSelector::PositionSelector(std::vector<int> indices) {
  if (indices.empty() || indices.size() > static_cast<std::size_t>(max_components)) {
    throw Error("a position selector picks 1 to " + std::to_string(max_components) +
                " state components, not " + std::to_string(indices.size()));
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] < 0) {
      throw Error("a position selector's indices are >= 0 (got " + std::to_string(indices[i]) +
                  ")");
    }
    if (std::find(indices.begin(), indices.begin() + static_cast<std::ptrdiff_t>(i), indices[i]) !=
        indices.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw Error("a position selector picks state component " + std::to_string(indices[i]) +
                  " twice");
    }
    indices_[i] = indices[i];
    rows_needed_ = std::max(rows_needed_, indices[i] + 1);
  }
  size_ = static_cast<int>(indices.size());
}

void PositionSelector::throw_too_few_rows(Eigen::Index state_rows, const char* term) const {
  const auto selected = indices();
  // check() calls this only when some index is out of range; name the first one.
  const int index =
      *std::find_if(selected.begin(), selected.end(), [&](int i) { return i >= state_rows; });
  throw Error(std::string(term) + ": state component " + std::to_string(index) +
              " selected, but the state has " + std::to_string(state_rows) + " components");
}

}  // namespace skein
