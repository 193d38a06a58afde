#include "skein/mpi/mpi_transport.hpp"

#include <cstdlib>
#include <limits>
#include <numeric>

#include <boost/mpi/collectives.hpp>
#include <boost/mpi/collectives/all_gatherv.hpp>
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/environment.hpp>
#include <mpi.h>

#include "skein/framework/error.hpp"

namespace skein::mpi {

namespace {

class MpiTransport final : public Transport {
 public:
  explicit MpiTransport(boost::mpi::communicator world) : world_(std::move(world)) {}

  std::string describe() const override {
    return "mpi, " + std::to_string(world_.size()) + " ranks";
  }
  int process_count() const override { return world_.size(); }
  int process() const override { return world_.rank(); }

  // Sizes first, then the bytes in one MPI_Allgatherv: plain chars, no serialisation.
  std::vector<std::string> all_gather(const std::string& mine) override {
    const int size = checked_size(mine.size());
    std::vector<int> sizes;
    boost::mpi::all_gather(world_, size, sizes);
    const std::vector<int> offsets = offsets_of(sizes);
    std::string all(total(sizes), '\0');
    boost::mpi::all_gatherv(world_, mine.data(), all.data(), sizes, offsets);
    bytes_sent_ += static_cast<long long>(mine.size()) * (world_.size() - 1);
    return split(all, sizes, offsets);
  }

  // Sizes by MPI_Alltoall, then the bytes by MPI_Alltoallv (Boost.MPI has no all-to-all
  // with varying sizes; its communicator is the MPI_Comm underneath).
  std::vector<std::string> all_to_all(const std::vector<std::string>& outgoing) override {
    SKEIN_ASSERT(static_cast<int>(outgoing.size()) == world_.size(), "one message per rank");
    std::vector<int> send_sizes;
    std::string send;
    for (int p = 0; p < world_.size(); ++p) {
      send_sizes.push_back(checked_size(outgoing[static_cast<std::size_t>(p)].size()));
      send += outgoing[static_cast<std::size_t>(p)];
      if (p != world_.rank()) bytes_sent_ += static_cast<long long>(outgoing[static_cast<std::size_t>(p)].size());
    }
    std::vector<int> receive_sizes;
    boost::mpi::all_to_all(world_, send_sizes, receive_sizes);
    std::vector<int> send_offsets = offsets_of(send_sizes);
    std::vector<int> receive_offsets = offsets_of(receive_sizes);
    std::string received(total(receive_sizes), '\0');
    const int status =
        MPI_Alltoallv(send.data(), send_sizes.data(), send_offsets.data(), MPI_CHAR,
                      received.data(), receive_sizes.data(), receive_offsets.data(), MPI_CHAR,
                      static_cast<MPI_Comm>(world_));
    if (status != MPI_SUCCESS) throw Error("MPI_Alltoallv failed with code " + std::to_string(status));
    return split(received, receive_sizes, receive_offsets);
  }

 private:
  static int checked_size(std::size_t bytes) {
    // MPI counts in int; one tick's message is far below 2 GiB (a prediction is a few
    // kilobytes), so a larger one is a bug.
    SKEIN_ASSERT(bytes < static_cast<std::size_t>(std::numeric_limits<int>::max()),
                 "transport message over 2 GiB");
    return static_cast<int>(bytes);
  }
  // MPI's displacements are int too, so the messages of all ranks together must fit.
  static std::size_t total(const std::vector<int>& sizes) {
    const long long sum = std::accumulate(sizes.begin(), sizes.end(), 0LL);
    SKEIN_ASSERT(sum < std::numeric_limits<int>::max(), "transport exchange over 2 GiB");
    return static_cast<std::size_t>(sum);
  }
  static std::vector<int> offsets_of(const std::vector<int>& sizes) {
    total(sizes);  // checks that every offset fits
    std::vector<int> offsets(sizes.size(), 0);
    for (std::size_t p = 1; p < sizes.size(); ++p) offsets[p] = offsets[p - 1] + sizes[p - 1];
    return offsets;
  }
  static std::vector<std::string> split(const std::string& all, const std::vector<int>& sizes,
                                        const std::vector<int>& offsets) {
    std::vector<std::string> parts;
    parts.reserve(sizes.size());
    for (std::size_t p = 0; p < sizes.size(); ++p) {
      parts.emplace_back(all, static_cast<std::size_t>(offsets[p]), static_cast<std::size_t>(sizes[p]));
    }
    return parts;
  }

  boost::mpi::communicator world_;
};

}  // namespace

struct MpiSession::State {
  boost::mpi::environment environment{boost::mpi::threading::funneled};
  boost::mpi::communicator world;
};

MpiSession::MpiSession() : state_(std::make_unique<State>()) {}
MpiSession::~MpiSession() = default;

int MpiSession::rank() const { return state_->world.rank(); }
int MpiSession::size() const { return state_->world.size(); }

std::shared_ptr<Transport> MpiSession::transport() const {
  return std::make_shared<MpiTransport>(state_->world);
}

void MpiSession::abort(int exit_code) const {
  state_->world.abort(exit_code);
  std::abort();  // MPI_Abort does not return; this only tells the compiler so
}

}  // namespace skein::mpi
