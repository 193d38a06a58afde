#include "processes.hpp"

#include <cstdlib>
#include <string>

#include "skein/framework/error.hpp"

namespace skein::cli {

Processes& processes() {
  static Processes current;
  return current;
}

int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) {
      const int size = std::atoi(value);
      if (size >= 1) return size;
    }
  }
  // A PMIx launcher names the rank but not always the size: MPI will tell.
  return std::getenv("PMIX_RANK") ? 0 : 1;
}

void require_one_process(const std::string& command) {
  if (!processes().shared()) return;
  throw InputError("'skein " + command + "' runs in one process, but mpirun started " +
                   std::to_string(processes().size) +
                   " ranks; only 'skein run' shares a run between ranks. Run it without "
                   "mpirun (--threads sets how many agents it solves at once)");
}

}  // namespace skein::cli
