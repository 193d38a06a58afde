#include "run_limits.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <unistd.h>

#include "skein/framework/error.hpp"
#include "skein/framework/mpc/controller.hpp"

namespace skein {

namespace {

// The machine's memory, or the container's where a cgroup (v2) limits it lower.
double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  double bytes = pages > 0 && page_size > 0
                     ? static_cast<double>(pages) * static_cast<double>(page_size)
                     : std::numeric_limits<double>::infinity();
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  double limit = 0.0;
  if (cgroup >> limit && limit > 0.0) bytes = std::min(bytes, limit);  // "max" reads as no limit
  return bytes;
}

std::string gibibytes(double bytes) {
  std::ostringstream text;
  text << std::setprecision(3) << bytes / (1024.0 * 1024.0 * 1024.0) << " GiB";
  return text.str();
}

// What one agent adds to the run's memory: per tick, in its inbox, in its decisions.
struct AgentMemory {
  double per_tick = 0.0;
  double inbox_words = 0.0;  // what every pair keeps of the last broadcast heard
  double broadcast = 0.0;    // its newest broadcast, kept for those who hear it
  double decisions = 0.0;
  int horizon_steps = 0;
};

AgentMemory agent_memory(const Agent& agent, double neighbours, int ticks_per_decision,
                         long long tick_count) {
  AgentMemory memory;
  const double state = static_cast<double>(agent.dynamics->state_dim());
  const double control = static_cast<double>(agent.dynamics->control_dim());
  memory.per_tick = 8.0 * (state + control + 3.0);  // one column of each track (track.hpp)
  const auto horizon = agent.controller->prediction_horizon();
  const double steps = horizon ? static_cast<double>(horizon->steps) : 0.0;
  memory.horizon_steps = horizon ? horizon->steps : 0;
  // Every pair that hears keeps what it last heard (an id and a pointer), a word and an
  // entry of who heard whom. The broadcast itself is kept once, however many hear it
  // (N + 2 states and their positions); the windows cut from it for a receiver live
  // only while that receiver decides (dmpc_loop.cpp), so a tick holds those of the
  // receivers being decided, which this lower bound leaves out.
  memory.inbox_words =
      neighbours * (static_cast<double>(sizeof(NeighbourWord)) + 24.0 + 4.0);
  if (horizon) memory.broadcast = (steps + 2.0) * 8.0 * (state + 3.0);
  const double decision_count =
      static_cast<double>(tick_count) / static_cast<double>(ticks_per_decision) + 1.0;
  // The entry and its answer (recorded_solve drops the log and population).
  memory.decisions =
      decision_count * (static_cast<double>(sizeof(DecisionRecord)) + 8.0 * steps * control);
  return memory;
}

// Where the inboxes are most of the bound, the network is the lever: on an all-to-all
// network every agent keeps word of every other, which a network with a reach keeps to
// those near it.
std::string inbox_advice(double inbox, double needed, const std::vector<double>& neighbours) {
  if (!(inbox > 0.5 * needed)) return "";
  const double everyone = static_cast<double>(neighbours.size()) - 1.0;
  const bool all_to_all =
      std::all_of(neighbours.begin(), neighbours.end(), [&](double k) { return k == everyone; });
  return "; " + gibibytes(inbox) + " of it is what each agent keeps of those it hears" +
         (all_to_all ? ", which on an all-to-all network is every other agent: a network with "
                       "a reach (the range-limited network) keeps it to those near each agent"
                     : ": a shorter network range keeps it to fewer");
}

}  // namespace

int whole_ratio(double numerator, double denominator, const std::string& what) {
  const auto steps = steps_per_period(numerator, denominator);
  if (!steps) {
    throw InputError(what + " (" + number_text(numerator) +
                     " s) must be a whole multiple of the base period (" +
                     number_text(denominator) + " s)");
  }
  return *steps;
}

int checked_tick_count(const LoopSettings& settings) {
  if (!std::isfinite(settings.base_period_s) || settings.base_period_s <= 0.0) {
    throw InputError("base_period_s must be > 0 (got " + number_text(settings.base_period_s) + ")");
  }
  if (!std::isfinite(settings.duration_s) || settings.duration_s <= 0.0) {
    throw InputError("duration_s must be > 0 (got " + number_text(settings.duration_s) + ")");
  }
  if (settings.threads < 0) throw InputError("threads must be >= 0");
  // Ticks are counted in int; far below that a run is already days of wall time.
  const double ticks = settings.duration_s / settings.base_period_s;
  if (!(ticks <= static_cast<double>(max_tick_count))) {
    throw InputError("duration_s / base_period_s = " + number_text(settings.duration_s) + " / " +
                     number_text(settings.base_period_s) + " is " + number_text(ticks) +
                     " ticks; a run may take at most " + std::to_string(max_tick_count) +
                     " ticks (shorten duration_s or lengthen base_period_s)");
  }
  return whole_ratio(settings.duration_s, settings.base_period_s, "duration_s");
}

// Heap overheads and solver work space come on top of the bound, so it is compared with
// a share of the machine's memory, not all of it.
void check_memory(const std::vector<Agent>& agents, const std::vector<double>& neighbours,
                  const std::vector<int>& ticks_per_decision, long long tick_count) {
  const double n = static_cast<double>(agents.size());
  double per_tick = 0.0;
  double inbox = 0.0;
  double decisions = 0.0;
  int longest_horizon = 0;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const AgentMemory memory =
        agent_memory(agents[i], neighbours[i], ticks_per_decision[i], tick_count);
    per_tick += memory.per_tick;
    inbox += memory.inbox_words;
    decisions += memory.decisions + memory.broadcast;
    longest_horizon = std::max(longest_horizon, memory.horizon_steps);
  }
  const double needed = static_cast<double>(tick_count + 1) * per_tick + inbox + decisions;
  constexpr double usable_share = 0.75;
  const double available = usable_share * physical_memory_bytes();
  if (needed > available) {
    throw InputError("this run would hold at least " + gibibytes(needed) + " in memory (" +
                     number_text(static_cast<double>(tick_count)) + " ticks of " + number_text(n) +
                     " agents, horizon up to " + std::to_string(longest_horizon) +
                     " steps), more than the " + gibibytes(available) +
                     " this machine allows a run; shorten duration_s, lengthen base_period_s, "
                     "or use fewer agents or a shorter horizon" +
                     inbox_advice(inbox, needed, neighbours));
  }
}

std::string at_time(int tick, double base_period_s) {
  return "t = " + number_text(tick * base_period_s) + " s";
}

}  // namespace skein
