#include "skein/framework/mpc/reference.hpp"

#include <string>

#include "skein/framework/error.hpp"

namespace skein {

namespace {

void check_size(Eigen::Index size) {
  if (size < 1 || size > PositionSelector::max_components) {
    throw Error("a reference has 1 to " + std::to_string(PositionSelector::max_components) +
                " components, not " + std::to_string(size));
  }
}

// The offset as stored, checked before it is copied into the bounded point.
SelectedPoint<double> checked_offset(int size, const Eigen::VectorXd& offset) {
  check_size(size);
  if (offset.size() == 0) return SelectedPoint<double>::Zero(size);
  if (offset.size() != size) {
    throw Error("a reference of " + std::to_string(size) + " components got an offset of " +
                std::to_string(offset.size()));
  }
  if (!offset.allFinite()) throw Error("a reference's offset must be finite");
  return offset;
}

}  // namespace

Reference::Reference(int size, Function function, Eigen::VectorXd offset)
    : function_(std::move(function)), offset_(checked_offset(size, offset)) {
  if (!function_) throw Error("a moving reference needs a function of time");
}

Reference Reference::fixed(const Eigen::Ref<const Eigen::VectorXd>& point) {
  check_size(point.size());
  if (!point.allFinite()) throw Error("a fixed reference point must be finite");
  return Reference(SelectedPoint<double>(point));
}

}  // namespace skein
