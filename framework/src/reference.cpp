#include "skein/framework/reference.hpp"

#include <string>

#include "skein/framework/error.hpp"

namespace skein {

Reference::Reference(int size, Function function, Eigen::VectorXd offset)
    : function_(std::move(function)),
      offset_(offset.size() == 0 ? Eigen::VectorXd::Zero(size) : std::move(offset)) {
  if (size < 1 || size > PositionSelector::max_components) {
    throw Error("a reference has 1 to " + std::to_string(PositionSelector::max_components) +
                " components, not " + std::to_string(size));
  }
  if (offset_.size() != size) {
    throw Error("a reference of " + std::to_string(size) + " components got an offset of " +
                std::to_string(offset_.size()));
  }
  if (!function_) throw Error("a moving reference needs a function of time");
  if (!offset_.allFinite()) throw Error("a reference's offset must be finite");
}

Reference Reference::fixed(const Eigen::Ref<const Eigen::VectorXd>& point) {
  if (point.size() < 1 || point.size() > PositionSelector::max_components) {
    throw Error("a reference has 1 to " + std::to_string(PositionSelector::max_components) +
                " components, not " + std::to_string(point.size()));
  }
  if (!point.allFinite()) throw Error("a fixed reference point must be finite");
  return Reference(Eigen::VectorXd(point));
}

SelectedPoint<double> Reference::at(double time_s) const {
  SelectedPoint<double> target = offset_;
  if (function_) {
    SelectedPoint<double> moving(offset_.size());
    function_(time_s, moving);
    target += moving;
  }
  return target;
}

}  // namespace skein
