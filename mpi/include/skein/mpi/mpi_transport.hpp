#pragma once
// MpiTransport: a run shared by the ranks of an MPI job (Boost.MPI over Open MPI), on
// one machine or many. Each rank runs `skein` (or a program of its own) on the same
// scenario; the DMPC loop partitions the agents among the ranks and exchanges what they
// decide through this transport (skein/framework/loop/transport.hpp).
//
// MpiSession starts MPI once per process and ends it at exit; a program that uses MPI
// itself may start it instead and hand the world communicator over.
#include <memory>
#include <string>
#include <vector>

#include "skein/framework/loop/transport.hpp"

namespace skein::mpi {

class MpiSession {
 public:
  // Starts MPI (threads: only the main thread calls it).
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const;
  int size() const;
  // The transport over the world communicator.
  std::shared_ptr<Transport> transport() const;
  // Ends every rank of the job at once with `exit_code`: what a rank that cannot go on
  // does, since the others would wait for it in the next exchange forever.
  [[noreturn]] void abort(int exit_code) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace skein::mpi
