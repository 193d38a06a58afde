#pragma once
// Leader takeover: when the leader falls silent, the next vehicle takes the lead and the
// formation's slots move to it (docs/formation.md, "Losing the leader").
//
// Every vehicle of a DMPC formation run (not a mission, not assembly) flies its MPC
// controller inside a LeaderTakeover, which decides each round whom the vehicle follows
// and swaps the MPC cost when that changes:
//
// - Heartbeat. Every broadcast carries, in Prediction::mode, the newest word of the
//   original leader (agent 0) its sender knows, heard directly or from others: a stamp,
//   1 + the round at which that leader broadcast is first heard fresh (0: none known).
//   The leader stamps its own; the others relay the largest stamp they heard. So a wing
//   out of the leader's range still knows that it is alive through the wings between.
// - Loss. The leader is lost for a vehicle when the newest heartbeat it knows is older
//   than problem.leader_timeout_s. A vehicle that never heard a heartbeat (no path to
//   the leader at all) does not call it lost: it keeps agent 0 as leader and, with no
//   prediction of it, has no slot (the run's summary warns).
// - Takeover. Once the leader is lost, the vehicle follows the lowest-id vehicle among
//   itself and the wings whose own broadcasts it heard no older than the timeout. Every
//   vehicle applies the same rule to the same numbers, so on a network where everyone
//   hears everyone they agree; the rule has no memory, so views that differed for a
//   while (one wing missed messages the others heard) agree again once the messages do.
// - Slots. Wing w follows new leader L at s_w - s_L, the offsets of the original slots
//   with L's slot as the origin (s_leader = 0): the same shape, translated, with a hole
//   where the lost leader flew. A formation that had formed is still formed at the
//   takeover, and no wing crosses another to get to a re-assigned slot.
//
// Each change of whom a vehicle follows is an event "leader_takeover: uav2 leads"; a
// wing that stops hearing the leader it follows while the heartbeat says it is alive
// records "leader_unheard: uav1" (and "leader_heard: uav1" when it hears it again), and
// flies on the last prediction it heard, extrapolated by the loop.
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "formation_config.hpp"
#include "skein/framework/mpc/controller.hpp"
#include "skein/framework/mpc/cost.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"

namespace skein::formation {

inline constexpr std::string_view kTakeoverEvent = "leader_takeover: ";
inline constexpr std::string_view kUnheardEvent = "leader_unheard: ";
inline constexpr std::string_view kHeardEvent = "leader_heard: ";
inline constexpr std::string_view kTakeoverSuffix = " leads";

// Whom one vehicle follows at one decision, by the rule above.
struct LeadView {
  int leader = 0;            // the vehicle it follows; itself when it leads
  bool leader_lost = false;  // agent 0's heartbeat is older than the timeout
  long long heartbeat = 0;   // the newest stamp of agent 0 it knows (0: none)
};

// `self` decides at controller step `step` (period dt_s) having heard `heard`.
LeadView view_lead(int self, int step, double dt_s, double timeout_s,
                   std::span<const NeighbourWord> heard);

// The costs a vehicle may fly: its own (with the scenario's `costs:` applied), the lead,
// or a wing's slot around another leader. Leader costs take their weights from agent
// 0's cost as the scenario set it, a wing's from its own.
class TakeoverCosts {
 public:
  explicit TakeoverCosts(std::shared_ptr<const Config> config) : config_(std::move(config)) {}
  // Called once the scenario's `costs:` are applied to each agent's cost, before the run.
  void set_applied(int agent, std::shared_ptr<const Cost> cost);

  std::shared_ptr<const Cost> cost(int self, int leader) const;
  const Config& config() const { return *config_; }
  // s_i in the original leader's frame: 0 for the leader itself.
  Eigen::Vector3d slot_m(int agent) const;

 private:
  std::shared_ptr<const Config> config_;
  std::vector<std::shared_ptr<const Cost>> applied_;
};

class LeaderTakeover final : public Controller {
 public:
  LeaderTakeover(int self, std::shared_ptr<const TakeoverCosts> costs,
                 std::unique_ptr<MpcController> mpc);

  // The MPC controller's: a takeover changes whom it follows, not what it is.
  std::string name() const override { return mpc_->name(); }
  double period_s() const override { return mpc_->period_s(); }
  std::optional<Horizon> prediction_horizon() const override { return mpc_->prediction_horizon(); }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override;
  // The MPC cost's, with the leader it will follow this round: a takeover decided in
  // decide() needs the new leader's prediction delivered.
  NeighbourInterest neighbour_interest(const ControlInput& input) const override;
  ControlDecision decide(const ControlInput& input) override;
  bool proposes_plans() const override { return mpc_->proposes_plans(); }
  void proposal_refused(const Eigen::VectorXd& state, const Eigen::VectorXd& kept_plan,
                        double time_s) override {
    mpc_->proposal_refused(state, kept_plan, time_s);
  }
  // Whom it follows and whether that leader is silent, then the MPC controller's state;
  // the cost it flies follows from whom it follows.
  bool migrates() const override { return mpc_->migrates(); }
  void save_state(wire::Writer& out) const override;
  void restore_state(wire::Reader& in) override;

  int leader() const { return leader_; }

 private:
  // Follows `leader` from now on: its cost (built once per leader) replaces the MPC's.
  void follow(int leader);

  int self_;
  std::shared_ptr<const TakeoverCosts> costs_;
  std::unique_ptr<MpcController> mpc_;
  int leader_ = 0;
  bool unheard_ = false;  // the leader it follows is silent beyond the timeout
  std::map<int, std::shared_ptr<const Cost>> cost_by_leader_;
};

// The leader named by a "leader_takeover: X leads" event, or nullopt for another event.
std::optional<std::string> takeover_leader(std::string_view event);

}  // namespace skein::formation
