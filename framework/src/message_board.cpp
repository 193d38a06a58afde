#include "message_board.hpp"

#include <algorithm>
#include <utility>

#include "skein/framework/error.hpp"

namespace skein {

void bound_positions(Mailbox& box) {
  if (box.positions_m.cols() == 0) return;
  const BoundingSphere sphere = bounding_sphere(box.positions_m);
  box.bound_center_m = sphere.center_m;
  box.bound_radius_m = sphere.radius_m;
}

MessageBoard::MessageBoard(int agent_count, const FaultModel* faults)
    : faults_(faults),
      delay_steps_(faults ? faults->delay_steps() : 0),
      depth_(delay_steps_ + 2),
      sent_(static_cast<std::size_t>(agent_count) * static_cast<std::size_t>(depth_)),
      sent_after_tick_(sent_.size(), -1),
      published_(static_cast<std::size_t>(agent_count), 0),
      known_(static_cast<std::size_t>(agent_count)) {}

void MessageBoard::publish(int sender, std::shared_ptr<const Mailbox> box) {
  const int after_tick = box->published_after_tick;
  publish_unseen(sender, after_tick);
  int& count = published_[static_cast<std::size_t>(sender)];
  sent_[static_cast<std::size_t>(sender) * depth_ + (count - 1) % depth_] = std::move(box);
}

void MessageBoard::publish_unseen(int sender, int after_tick) {
  int& count = published_[static_cast<std::size_t>(sender)];
  const std::size_t slot = static_cast<std::size_t>(sender) * depth_ + count % depth_;
  sent_[slot].reset();
  sent_after_tick_[slot] = after_tick;
  ++count;
}

void MessageBoard::fill(int sender, std::shared_ptr<const Mailbox> box) {
  const int count = published_[static_cast<std::size_t>(sender)];
  const std::size_t base = static_cast<std::size_t>(sender) * depth_;
  for (int k = std::max(0, count - depth_); k < count; ++k) {
    const std::size_t slot = base + static_cast<std::size_t>(k % depth_);
    if (sent_after_tick_[slot] == box->published_after_tick) {
      sent_[slot] = std::move(box);
      return;
    }
  }
}

void MessageBoard::forget_contents(int sender) {
  const std::size_t base = static_cast<std::size_t>(sender) * depth_;
  for (std::size_t k = base; k < base + static_cast<std::size_t>(depth_); ++k) sent_[k].reset();
}

std::vector<std::shared_ptr<const Mailbox>> MessageBoard::kept(int sender) const {
  const int count = published_[static_cast<std::size_t>(sender)];
  const std::size_t base = static_cast<std::size_t>(sender) * depth_;
  std::vector<std::shared_ptr<const Mailbox>> boxes;
  for (int k = std::max(0, count - depth_); k < count; ++k) {
    boxes.push_back(sent_[base + static_cast<std::size_t>(k % depth_)]);
  }
  return boxes;
}

std::vector<MessageBoard::Heard> MessageBoard::take_row(int receiver) {
  return std::exchange(known_[static_cast<std::size_t>(receiver)], {});
}

void MessageBoard::set_row(int receiver, std::vector<Heard> row) {
  known_[static_cast<std::size_t>(receiver)] = std::move(row);
}

std::ptrdiff_t MessageBoard::newest_arrived_slot(int sender, int tick, int period_ticks) const {
  const int count = published_[static_cast<std::size_t>(sender)];
  const auto base = static_cast<std::ptrdiff_t>(sender) * depth_;
  for (int k = count - 1; k >= 0 && k >= count - depth_; --k) {
    const std::ptrdiff_t slot = base + k % depth_;
    if (sent_after_tick_[static_cast<std::size_t>(slot)] + delay_steps_ * period_ticks < tick) {
      return slot;
    }
  }
  return -1;
}

namespace {

// The first of a receiver's heard senders (by id) not below `sender`.
template <class Known>
auto first_not_below(Known& known, int sender) {
  return std::lower_bound(known.begin(), known.end(), sender,
                          [](const MessageBoard::Heard& h, int id) { return h.sender < id; });
}

}  // namespace

const MessageBoard::Heard* MessageBoard::find(int receiver, int sender) const {
  const auto& known = known_[static_cast<std::size_t>(receiver)];
  const auto it = first_not_below(known, sender);
  return it != known.end() && it->sender == sender ? &*it : nullptr;
}

const Mailbox* MessageBoard::hear(int receiver, int sender, int tick, int period_ticks,
                                  bool carried) {
  auto& known = known_[static_cast<std::size_t>(receiver)];
  const auto at = first_not_below(known, sender);
  const bool heard = at != known.end() && at->sender == sender;
  const Mailbox* was = heard ? at->box.get() : nullptr;
  const std::ptrdiff_t slot = newest_arrived_slot(sender, tick, period_ticks);
  if (slot < 0) return was;
  const int arrived_after_tick = sent_after_tick_[static_cast<std::size_t>(slot)];
  if (was && arrived_after_tick <= was->published_after_tick) return was;
  const bool lost =
      !carried || (faults_ && faults_->lost(sender, receiver, 2LL * (arrived_after_tick + 1)));
  if (lost) {
    ++lost_;
    return was;
  }
  const std::shared_ptr<const Mailbox>& arrived = sent_[static_cast<std::size_t>(slot)];
  SKEIN_ASSERT(arrived, "a broadcast a receiver here can hear has its contents here");
  ++delivered_;
  if (heard) {
    at->box = arrived;
  } else {
    known.insert(at, Heard{sender, arrived});
  }
  return arrived.get();
}

void MessageBoard::out_of_reach(int receiver, int tick, int period_ticks,
                                std::span<const int> asked) {
  long long unheard = arrived_count(tick, period_ticks);
  if (arrived(receiver, tick, period_ticks)) --unheard;
  for (const int sender : asked) {
    if (arrived(sender, tick, period_ticks)) --unheard;
  }
  lost_ += unheard;
}

long long MessageBoard::arrived_count(int tick, int period_ticks) {
  if (tick != counted_tick_) {
    counted_tick_ = tick;
    arrived_counts_.clear();
  }
  for (const auto& [period, count] : arrived_counts_) {
    if (period == period_ticks) return count;
  }
  long long count = 0;
  for (std::size_t sender = 0; sender < published_.size(); ++sender) {
    if (arrived(static_cast<int>(sender), tick, period_ticks)) ++count;
  }
  arrived_counts_.emplace_back(period_ticks, count);
  return count;
}

}  // namespace skein
