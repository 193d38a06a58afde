#pragma once
// StepRange: which horizon steps q a summed term runs over, q = first .. N - end_offset.
//
// Formulations differ here: a term over q = 1 .. N charges every state the plan moves;
// the paper's eq. 3-10 sums q = 0 .. N-1 and charges k+N in a terminal term instead.
#include <algorithm>

#include <Eigen/Core>

namespace skein {

struct StepRange {
  int first = 1;       // q of the first charged step (0 is the current state x(k))
  int end_offset = 0;  // the last charged step is N - end_offset

  // One past the last charged column of an (N + 1)-column state matrix; <= first when
  // the range is empty.
  Eigen::Index end(Eigen::Index columns) const {
    return std::max<Eigen::Index>(0, columns - end_offset);
  }
};

}  // namespace skein
