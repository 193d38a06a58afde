#pragma once
// ThreadRanks: R transports (transport.hpp) joined in one process, one per thread, so
// that tests (and the sanitizer builds) can share a run between "processes" without
// MPI. Each exchange waits until every rank has given its part, as an MPI collective
// does.
#include <barrier>
#include <memory>
#include <string>
#include <vector>

#include "skein/framework/loop/transport.hpp"

namespace skein::testing {

class ThreadRanks {
 public:
  explicit ThreadRanks(int size)
      : size_(size),
        barrier_(size),
        gathered_(static_cast<std::size_t>(size)),
        exchanged_(static_cast<std::size_t>(size), std::vector<std::string>(static_cast<std::size_t>(size))) {}

  std::shared_ptr<Transport> transport(int rank) { return std::make_shared<Rank>(*this, rank); }

 private:
  class Rank final : public Transport {
   public:
    Rank(ThreadRanks& group, int rank) : group_(group), rank_(rank) {}
    std::string describe() const override { return "thread ranks"; }
    int process_count() const override { return group_.size_; }
    int process() const override { return rank_; }
    std::vector<std::string> all_gather(const std::string& mine) override {
      group_.gathered_[static_cast<std::size_t>(rank_)] = mine;
      group_.barrier_.arrive_and_wait();
      std::vector<std::string> all = group_.gathered_;
      group_.barrier_.arrive_and_wait();  // nobody writes again before all have read
      bytes_sent_ += static_cast<long long>(mine.size()) * (group_.size_ - 1);
      return all;
    }
    std::vector<std::string> all_to_all(const std::vector<std::string>& outgoing) override {
      for (int p = 0; p < group_.size_; ++p) {
        group_.exchanged_[static_cast<std::size_t>(rank_)][static_cast<std::size_t>(p)] =
            outgoing[static_cast<std::size_t>(p)];
        if (p != rank_) bytes_sent_ += static_cast<long long>(outgoing[static_cast<std::size_t>(p)].size());
      }
      group_.barrier_.arrive_and_wait();
      std::vector<std::string> incoming;
      for (int p = 0; p < group_.size_; ++p) {
        incoming.push_back(group_.exchanged_[static_cast<std::size_t>(p)][static_cast<std::size_t>(rank_)]);
      }
      group_.barrier_.arrive_and_wait();
      return incoming;
    }

   private:
    ThreadRanks& group_;
    int rank_;
  };

  int size_;
  std::barrier<> barrier_;
  std::vector<std::string> gathered_;
  std::vector<std::vector<std::string>> exchanged_;
};

}  // namespace skein::testing
