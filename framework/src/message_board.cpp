#include "message_board.hpp"

namespace skein {

void bound_positions(Mailbox& box) {
  if (box.positions_m.cols() == 0) return;
  const Eigen::Vector3d low = box.positions_m.rowwise().minCoeff();
  const Eigen::Vector3d high = box.positions_m.rowwise().maxCoeff();
  box.bound_center_m = 0.5 * (low + high);
  box.bound_radius_m = (box.positions_m.colwise() - box.bound_center_m).colwise().norm().maxCoeff();
}

MessageBoard::MessageBoard(int agent_count, const FaultModel* faults)
    : faults_(faults),
      delay_steps_(faults ? faults->delay_steps() : 0),
      sent_(static_cast<std::size_t>(agent_count)),
      known_(static_cast<std::size_t>(agent_count),
             std::vector<std::shared_ptr<const Mailbox>>(static_cast<std::size_t>(agent_count))) {}

void MessageBoard::publish(int sender, std::shared_ptr<const Mailbox> box) {
  auto& sent = sent_[static_cast<std::size_t>(sender)];
  sent.push_back(std::move(box));
  // The newest arrived broadcast is at most delay + 1 publications back.
  while (sent.size() > static_cast<std::size_t>(delay_steps_) + 2) sent.pop_front();
}

const Mailbox* MessageBoard::newest_arrived(int sender, int tick, int period_ticks) const {
  const auto& sent = sent_[static_cast<std::size_t>(sender)];
  for (auto it = sent.rbegin(); it != sent.rend(); ++it) {
    if ((*it)->published_after_tick + delay_steps_ * period_ticks < tick) return it->get();
  }
  return nullptr;
}

const Mailbox* MessageBoard::hear(int receiver, int sender, int tick, int period_ticks,
                                  bool carried) {
  auto& known = known_[static_cast<std::size_t>(receiver)][static_cast<std::size_t>(sender)];
  const Mailbox* arrived = newest_arrived(sender, tick, period_ticks);
  if (arrived && (!known || arrived->published_after_tick > known->published_after_tick)) {
    const bool lost =
        !carried ||
        (faults_ && faults_->lost(sender, receiver, 2LL * (arrived->published_after_tick + 1)));
    if (lost) {
      ++lost_;
    } else {
      ++delivered_;
      for (const auto& box : sent_[static_cast<std::size_t>(sender)]) {
        if (box.get() == arrived) known = box;
      }
    }
  }
  return known.get();
}

bool MessageBoard::current(int receiver, int sender, int tick, int period_ticks) const {
  const auto& known = known_[static_cast<std::size_t>(receiver)][static_cast<std::size_t>(sender)];
  if (!known || known.get() != newest_arrived(sender, tick, period_ticks)) return false;
  // Where messages can be lost, silence does not tell a sender that dropped out (and
  // flies on its committed plan) from one whose newer broadcast was lost: only this
  // round's broadcast is current word. Where none is ever lost, silence means the
  // sender stopped, and its last broadcast stays current.
  const bool lossy = faults_ && faults_->settings().message_loss_probability > 0.0;
  return !lossy || known->published_after_tick == tick - 1 - delay_steps_ * period_ticks;
}

bool MessageBoard::proposal_arrives(int sender, int receiver, int tick) const {
  return !faults_ || !faults_->lost(sender, receiver, 2LL * tick + 1);
}

}  // namespace skein
