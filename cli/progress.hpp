#pragma once
// Progress of a long run on stderr: step, simulated time, elapsed wall time and an
// estimate of what is left. On a terminal one line is rewritten in place; otherwise (when
// asked for with --progress) a line at most every few seconds. stdout stays for results.
#include <chrono>
#include <cstdio>
#include <string>

#include "skein/framework/loop/dmpc_loop.hpp"

namespace skein::cli {

class ProgressDisplay final : public LoopObserver {
 public:
  // `label` starts each line ("paper-sim3"); nothing is shown unless `enabled`.
  ProgressDisplay(std::string label, bool enabled);
  ~ProgressDisplay() override;
  void on_tick(int tick, int tick_count, double time_s) override;

  bool enabled() const { return enabled_; }

 private:
  void print(int tick, int tick_count, double time_s, double elapsed_s);

  std::string label_;
  bool enabled_ = false;
  bool terminal_ = false;
  bool line_open_ = false;
  std::chrono::steady_clock::time_point start_;
  double last_print_s_ = -1e9;
};

}  // namespace skein::cli
