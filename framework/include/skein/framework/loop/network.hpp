#pragma once
// Network: who hears whom. Decides, at each controller step, which of the other
// agents' broadcasts reach an agent.
//
// A network that says how far a broadcast can carry (reach_m) lets the loop follow only
// the pairs within that distance: it finds them through a spatial index each decision
// tick, so hearing costs each receiver its neighbours, not the fleet. One that does not
// is asked about every pair, as the paper's all-to-all network must be.
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

namespace skein {

class Network {
 public:
  virtual ~Network() = default;
  virtual std::string describe() const = 0;
  // Whether `receiver` hears `sender`'s latest broadcast, given where both are now.
  virtual bool delivers(int sender, int receiver, const Eigen::Vector3d& sender_position_m,
                        const Eigen::Vector3d& receiver_position_m) const = 0;
  // The farthest apart (Euclidean, 3-D) two agents can be and still hear each other, if
  // the network bounds it: `delivers` must then be false for every pair farther apart.
  // None (the default): no bound, and every pair is asked.
  virtual std::optional<double> reach_m() const { return std::nullopt; }
  // Whether every broadcast reaches every receiver, whatever the positions. On such a
  // network (and without message loss) a sender that goes silent has stopped sending,
  // which the safety scheme may rely on; the default, false, promises nothing.
  virtual bool delivers_everything() const { return false; }
};

// Everyone hears everyone (the paper's assumption).
class AllToAllNetwork final : public Network {
 public:
  std::string describe() const override { return "all-to-all"; }
  bool delivers(int, int, const Eigen::Vector3d&, const Eigen::Vector3d&) const override {
    return true;
  }
  bool delivers_everything() const override { return true; }
};

// An agent hears the agents within `range_m` of it (Euclidean, 3-D).
class RangeLimitedNetwork final : public Network {
 public:
  explicit RangeLimitedNetwork(double range_m);  // range_m > 0, else InputError
  std::string describe() const override;
  bool delivers(int sender, int receiver, const Eigen::Vector3d& sender_position_m,
                const Eigen::Vector3d& receiver_position_m) const override;
  std::optional<double> reach_m() const override { return range_m_; }
  double range_m() const { return range_m_; }

 private:
  double range_m_;
};

}  // namespace skein
