#include "skein/framework/metrics/settled_time.hpp"

namespace skein {

double settled_since_s(const std::vector<double>& times_s, const std::function<double(int)>& value,
                       double threshold, const SettledWindow& window) {
  const int end = window.end < 0 ? static_cast<int>(times_s.size()) : window.end;
  const auto settled = [&](int t) {
    const double v = value(t);
    return window.bound == Bound::below ? v < threshold : v <= threshold;
  };
  double since = std::numeric_limits<double>::quiet_NaN();
  for (int t = end - 1;
       t >= 0 && settled(t) && times_s[static_cast<std::size_t>(t)] >= window.from_s; --t) {
    since = times_s[static_cast<std::size_t>(t)];
  }
  return since;
}

}  // namespace skein
