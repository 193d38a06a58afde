#pragma once
// The processes a `skein` command runs in: one, or the ranks of an MPI job started by
// mpirun (built with SKEIN_WITH_MPI). Only `skein run` can be shared between ranks;
// rank 0 writes its run directory and prints its summary, the others stay silent.
#include <memory>
#include <string>

#include "skein/framework/loop/transport.hpp"

namespace skein::cli {

struct Processes {
  std::shared_ptr<Transport> transport;  // null: one process
  int rank = 0;
  int size = 1;

  bool shared() const { return size > 1; }
  bool speaks() const { return rank == 0; }
};

// Set once by main before any command runs.
Processes& processes();

// The ranks an MPI launcher says this process belongs to: 1 when none started it, 0 when
// one did without saying how many (PMIx). Read from the variables Open MPI, PMI (MPICH,
// srun) and PMIx set, without MPI, so that a build without it can tell that it was started
// by mpirun.
int launcher_world_size();

// Throws InputError naming `command` unless it runs in one process.
void require_one_process(const std::string& command);

}  // namespace skein::cli
