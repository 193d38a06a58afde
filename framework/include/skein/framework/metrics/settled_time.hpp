#pragma once
// When a recorded quantity settled: the first time from which it stays below a
// threshold to the end (a formation formed, a tracking error converged):
//
//   t_s = min { t_i : value(t_j) < threshold for every j >= i }
//
// NaN unless the last value is below it. A first kept tick (`from_s`) and an end (the
// quantity is judged up to tick end - 1) restrict the window; `Bound::at_or_below`
// counts a value equal to the threshold as settled.
#include <functional>
#include <limits>
#include <vector>

namespace skein {

enum class Bound { below, at_or_below };

struct SettledWindow {
  int end = -1;  // ticks 0 .. end - 1; -1: all of them
  double from_s = -std::numeric_limits<double>::infinity();
  Bound bound = Bound::below;
};

// `value(tick)` for tick in the window; `times_s` one per tick.
double settled_since_s(const std::vector<double>& times_s, const std::function<double(int)>& value,
                       double threshold, const SettledWindow& window = {});

}  // namespace skein
