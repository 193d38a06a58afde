#include "skein/formation/formation_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skein/framework/error.hpp"

namespace skein::formation {

std::vector<std::string> shape_names() {
  return {"gable", "wedge", "diamond", "line_abreast", "column", "circle", "block"};
}

Shape parse_shape(const std::string& name) {
  if (name == "gable" || name == "v") return Shape::gable;
  if (name == "wedge") return Shape::wedge;
  if (name == "diamond") return Shape::diamond;
  if (name == "line_abreast") return Shape::line_abreast;
  if (name == "column") return Shape::column;
  if (name == "circle") return Shape::circle;
  if (name == "block") return Shape::block;
  throw InputError("unknown formation shape " + quote_input(name) +
                   "; valid shapes: " + join(shape_names()));
}

std::vector<Eigen::Vector3d> make_slots(Shape shape, int wings, double s) {
  std::vector<Eigen::Vector3d> slots;
  slots.reserve(static_cast<std::size_t>(std::max(wings, 0)));
  // block: the row width, and how many slots the last row holds.
  const int width = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(wings)))));
  const int last_row_slots = wings - width * ((std::max(wings, 1) - 1) / width);
  for (int k = 1; k <= wings; ++k) {
    const double rank = std::ceil(k / 2.0);
    const double side = k % 2 == 1 ? 1.0 : -1.0;  // left (north while heading east) first
    switch (shape) {
      case Shape::gable:
        slots.emplace_back(-s * rank, side * s * rank, 0.0);
        break;
      case Shape::line_abreast:
        slots.emplace_back(0.0, side * s * rank, 0.0);
        break;
      case Shape::column:
        slots.emplace_back(-s * k, 0.0, 0.0);
        break;
      case Shape::diamond: {
        // Three slots per diamond: left, right, tail.
        const int diamond = (k - 1) / 3;
        const int member = (k - 1) % 3;
        const double front = -s * (2.0 * diamond + 1.0);
        if (member == 0) slots.emplace_back(front, s, 0.0);
        if (member == 1) slots.emplace_back(front, -s, 0.0);
        if (member == 2) slots.emplace_back(front - s, 0.0, 0.0);
        break;
      }
      case Shape::wedge: {
        // Row r (1, 2, ...) holds r + 1 slots; find the row and place in it.
        int row = 1;
        int first = 1;
        while (k >= first + row + 1) {
          first += row + 1;
          ++row;
        }
        const int index = k - first;
        slots.emplace_back(-s * row, s * (row / 2.0 - index), 0.0);
        break;
      }
      case Shape::block: {
        const int row = (k - 1) / width;  // 0: the row right behind the leader
        const int index = (k - 1) % width;
        const bool last = row == (wings - 1) / width;
        const int in_row = last ? last_row_slots : width;
        slots.emplace_back(-s * (row + 1), s * ((in_row - 1) / 2.0 - index), 0.0);
        break;
      }
      case Shape::circle: {
        const double angle = std::numbers::pi + 2.0 * std::numbers::pi * (k - 1) / wings;
        slots.emplace_back(s * std::cos(angle), s * std::sin(angle), 0.0);
        break;
      }
    }
  }
  return slots;
}

Eigen::Vector3d slot_position(const Eigen::Vector3d& leader_position_m, double leader_heading_rad,
                              const Eigen::Vector3d& offset_m) {
  const double c = std::cos(leader_heading_rad);
  const double s = std::sin(leader_heading_rad);
  return leader_position_m + Eigen::Vector3d(c * offset_m.x() - s * offset_m.y(),
                                             s * offset_m.x() + c * offset_m.y(), offset_m.z());
}

}  // namespace skein::formation
