#include "progress.hpp"

#include <unistd.h>

#include <cmath>

namespace skein::cli {

namespace {

// A terminal is redrawn a few times a second; a log gets a line every few seconds.
constexpr double kTerminalInterval_s = 0.2;
constexpr double kLogInterval_s = 5.0;

std::string duration(double seconds) {
  char text[32];
  if (seconds < 60.0) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else {
    std::snprintf(text, sizeof text, "%d min %02d s", static_cast<int>(seconds / 60.0),
                  static_cast<int>(std::fmod(seconds, 60.0)));
  }
  return text;
}

}  // namespace

ProgressDisplay::ProgressDisplay(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), start_(std::chrono::steady_clock::now()) {
  terminal_ = ::isatty(STDERR_FILENO) != 0;
}

ProgressDisplay::~ProgressDisplay() {
  if (line_open_) std::fputs("\n", stderr);
}

void ProgressDisplay::on_tick(int tick, int tick_count, double time_s) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const bool last = tick == tick_count;
  if (!last && elapsed - last_print_s_ < (terminal_ ? kTerminalInterval_s : kLogInterval_s)) {
    return;
  }
  last_print_s_ = elapsed;
  print(tick, tick_count, time_s, elapsed);
}

void ProgressDisplay::print(int tick, int tick_count, double time_s, double elapsed_s) {
  const double done = tick_count > 0 ? static_cast<double>(tick) / tick_count : 1.0;
  const std::string left = done > 0.0
                               ? "about " + duration(elapsed_s * (1.0 - done) / done) + " left"
                               : "estimating what is left";
  char line[256];
  std::snprintf(line, sizeof line, "%s: step %d/%d, t = %.1f s, elapsed %s, %s", label_.c_str(),
                tick, tick_count, time_s, duration(elapsed_s).c_str(), left.c_str());
  if (terminal_) {
    std::fprintf(stderr, "\r%s\033[K", line);  // rewrite the line in place
    line_open_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace skein::cli
