#pragma once
// Transport: how the processes of one run share what their agents decide.
//
// A run's agents may be decided in several processes (MPI ranks, on one machine or
// many). Every process builds the whole scenario, but runs only the controllers of the
// agents it owns (which agents those are changes as the partition is redone,
// LoopSettings::repartition_every_s). At each decision the DMPC loop hands the transport
// what the others must know and receives theirs:
// - on a network with a reach, without the safety scheme (a local run), each process
//   steps and hears for its own agents alone, and sends each other process the states
//   and new broadcasts of its agents within the network's reach of that process's
//   agents (its halo);
// - otherwise every process steps every agent, from each decision's control and the
//   metadata of each broadcast that every process learns, and is sent the predictions
//   its own receivers need.
// The loop does not know how the bytes travel: in one process (the default) there is
// nobody to send to, and nothing is serialised.
//
// Both exchanges are collective: every process calls them in the same order, as the
// loop does (the same run, the same ticks, the same phases).
#include <memory>
#include <string>
#include <vector>

namespace skein {

class Transport {
 public:
  virtual ~Transport() = default;
  virtual std::string describe() const = 0;
  // How many processes share the run, and which of them this is (0..count-1). Process 0
  // writes the run directory and prints the summary.
  virtual int process_count() const = 0;
  virtual int process() const = 0;
  // Every process gives its bytes; every process receives all of them, by process.
  virtual std::vector<std::string> all_gather(const std::string& mine) = 0;
  // outgoing[p] goes to process p (outgoing[process()] stays here); the result holds
  // what each process sent this one, by process.
  virtual std::vector<std::string> all_to_all(const std::vector<std::string>& outgoing) = 0;

  // Bytes this process has sent to the others so far (its own share not counted).
  long long bytes_sent() const { return bytes_sent_; }

 protected:
  long long bytes_sent_ = 0;
};

// One process owns every agent: the default.
class InProcessTransport final : public Transport {
 public:
  std::string describe() const override { return "in-process"; }
  int process_count() const override { return 1; }
  int process() const override { return 0; }
  std::vector<std::string> all_gather(const std::string& mine) override { return {mine}; }
  std::vector<std::string> all_to_all(const std::vector<std::string>& outgoing) override {
    return outgoing;
  }
};

}  // namespace skein
