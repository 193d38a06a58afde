#pragma once
// MessageBoard: what each agent has heard from each other agent, under the network and
// the fault model (fault_model.hpp). Internal to the DMPC loop.
//
// Every broadcast is published once, after the decisions of a tick, and kept by the
// board for as long as some receiver may still hear it. A receiver at a decision tick
// hears the newest broadcast that has arrived (published before the tick, plus the
// fault model's delay in the receiver's decision periods), unless the network does not
// carry it (out of range) or the fault model loses it; then it keeps what it heard
// last, which grows older.
//
// What a receiver heard is kept for the senders it heard, in id order, not as a row of
// the whole fleet: on a network with a reach (network.hpp) that is its neighbours, past
// and present.
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/loop/committed_plan.hpp"
#include "skein/framework/loop/fault_model.hpp"
#include "skein/framework/mpc/prediction.hpp"

namespace skein {

struct Mailbox {
  int published_after_tick = -1;  // -1: before the run
  int mode = 0;                   // the sender's Prediction::mode
  // Without the safety scheme: the sender's prediction and its positions.
  Prediction prediction;
  Eigen::Matrix3Xd positions_m;
  // A sphere holding every column of positions_m, for neighbour culling: a receiver
  // farther from it than its interest's reach needs none of them.
  Eigen::Vector3d bound_center_m = Eigen::Vector3d::Zero();
  double bound_radius_m = 0.0;
  // With it: the sender's committed plan, which reaches its rest however old it is.
  std::shared_ptr<const CommittedPlan> plan;
  // In a run shared by several processes (transport.hpp), a broadcast decided in another
  // process is kept here as what culling reads (the prediction's times and column count,
  // with no rows, and the bounding sphere); its states come from the sender's process
  // when a receiver here needs them.
  bool contents_elsewhere = false;
};

// Sets the box's bounding sphere from its positions_m (the centre of their bounding box,
// and the largest distance from it).
void bound_positions(Mailbox& box);

class MessageBoard {
 public:
  MessageBoard(int agent_count, const FaultModel* faults);

  void publish(int sender, std::shared_ptr<const Mailbox> box);
  // A broadcast published at `after_tick` whose contents this board does not hold (a
  // sender far from every receiver here, in a run whose processes keep only what their
  // own receivers can hear): its time still counts, for the messages it makes lost.
  void publish_unseen(int sender, int after_tick);
  // The contents of one of the sender's broadcasts that publish_unseen announced, now
  // that some receiver here may hear it; a broadcast no longer among the last it keeps
  // is not needed and is dropped.
  void fill(int sender, std::shared_ptr<const Mailbox> box);
  // Forgets the contents of the sender's broadcasts (their times stay): no receiver here
  // can hear them. What a receiver heard already stays with it.
  void forget_contents(int sender);
  // The sender's broadcasts this board keeps, oldest first (null: contents not held).
  std::vector<std::shared_ptr<const Mailbox>> kept(int sender) const;
  // What `receiver`, deciding at `tick` every `period_ticks`, knows of `sender` after
  // this tick's delivery (null if it never heard it); `carried` is the network's word
  // on whether the pair can hear each other now.
  const Mailbox* hear(int receiver, int sender, int tick, int period_ticks, bool carried);
  // What `receiver` heard last of `sender` (null if it never heard it): all that the
  // safety scheme's check of the receiver's proposal reads of the sender.
  const Mailbox* heard(int receiver, int sender) const {
    const Heard* found = find(receiver, sender);
    return found ? found->box.get() : nullptr;
  }

  // Hearing for a receiver asked this tick about the senders in `asked` only (without
  // itself, every sender it ever heard among them): every other sender is out of the
  // network's reach, so each of their broadcasts that has arrived is lost to it, counted
  // as hear(..., carried = false) would count it, without a step per sender.
  void out_of_reach(int receiver, int tick, int period_ticks, std::span<const int> asked);

  // A receiver's senders it heard some broadcast of, in id order.
  struct Heard {
    int sender = 0;
    std::shared_ptr<const Mailbox> box;  // the newest it heard
  };
  const std::vector<Heard>& heard_by(int receiver) const {
    return known_[static_cast<std::size_t>(receiver)];
  }
  // The same senders, ids alone (RunRecord::heard_ever).
  std::vector<int> senders_heard(int receiver) const {
    std::vector<int> senders;
    senders.reserve(heard_by(receiver).size());
    for (const Heard& heard : heard_by(receiver)) senders.push_back(heard.sender);
    return senders;
  }
  // A receiver's row, for the process it moves to: taken whole from here, set there.
  std::vector<Heard> take_row(int receiver);
  void set_row(int receiver, std::vector<Heard> row);

  long long delivered() const { return delivered_; }
  long long lost() const { return lost_; }

 private:
  // The slot of the newest of the sender's broadcasts that has arrived at `tick` for a
  // receiver deciding every `period_ticks` (its contents may be held elsewhere), or -1.
  std::ptrdiff_t newest_arrived_slot(int sender, int tick, int period_ticks) const;
  bool arrived(int sender, int tick, int period_ticks) const {
    return newest_arrived_slot(sender, tick, period_ticks) >= 0;
  }
  const Heard* find(int receiver, int sender) const;
  // How many senders have some broadcast arrived at `tick` for a receiver deciding every
  // `period_ticks` (kept for the tick's periods, which are few).
  long long arrived_count(int tick, int period_ticks);

  const FaultModel* faults_;
  int delay_steps_ = 0;
  // The newest arrived broadcast is at most delay + 1 publications back, so each sender
  // keeps its last delay + 2, in a ring of its own: [sender * depth_ + publication %
  // depth_] (a deque a sender would cost a block of half a kilobyte, fleet-wide).
  int depth_ = 2;
  std::vector<std::shared_ptr<const Mailbox>> sent_;
  std::vector<int> sent_after_tick_;       // each slot's publication time, held or not
  std::vector<int> published_;             // [sender]: how many broadcasts it published
  std::vector<std::vector<Heard>> known_;  // [receiver], by sender id
  int counted_tick_ = -1;
  std::vector<std::pair<int, long long>> arrived_counts_;  // at counted_tick_: period, count
  long long delivered_ = 0;
  long long lost_ = 0;
};

}  // namespace skein
