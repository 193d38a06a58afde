#pragma once
// Track: one agent's series of fixed-size vectors over a run's ticks (its states, its
// controls or its positions), held as the columns of one contiguous block.
//
// A RunRecord of 1000 agents and 600 ticks would otherwise be 1.8 million small heap
// vectors (one allocation each, with its header and the allocator's rounding on top of
// the numbers); a track is one allocation per agent and series, and reading tick t is
// a view into it. `operator[]` returns an Eigen map, usable wherever a vector was read
// (arithmetic, norms, element access, `head<2>()`); passed to a function taking a
// `const Eigen::VectorXd&` it converts to a copy.
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/error.hpp"

namespace skein {

// `Rows`: the vector size fixed at compile time (3 for positions), or Eigen::Dynamic for
// a size fixed by the track's first vector (states and controls, whose sizes come from
// the agent's dynamics).
template <int Rows>
class BasicTrack {
 public:
  using Vector = Eigen::Matrix<double, Rows, 1>;
  using View = Eigen::Map<const Vector>;
  using MutableView = Eigen::Map<Vector>;

  BasicTrack() = default;
  // An empty track of vectors of `dim` entries (the only size a fixed track takes).
  explicit BasicTrack(int dim) : dim_(dim) {
    SKEIN_ASSERT(dim >= 0 && (Rows == Eigen::Dynamic || dim == Rows),
                 "a track's vector size is not negative and matches its fixed size");
  }
  // The vectors in order; all of one size.
  BasicTrack(std::initializer_list<Eigen::VectorXd> vectors) {
    for (const auto& v : vectors) push_back(v);
  }

  // Vectors per tick: fixed at construction, else by the first push_back.
  int dim() const { return dim_; }
  int size() const { return dim_ == 0 ? count_ : static_cast<int>(data_.size()) / dim_; }
  bool empty() const { return size() == 0; }

  // Room for `ticks` vectors without reallocating: the loop knows a run's tick count,
  // and a track grown by doubling could hold up to twice what it needs.
  void reserve(int ticks) {
    SKEIN_ASSERT(ticks >= 0, "a track reserves a non-negative tick count");
    if (dim_ > 0) data_.reserve(static_cast<std::size_t>(ticks) * static_cast<std::size_t>(dim_));
    reserved_ticks_ = ticks;
  }

  // Appends one tick (amortised constant time). The first vector of a dynamic track
  // that was built without a size fixes its size; every later one must match.
  void push_back(const Eigen::Ref<const Eigen::VectorXd>& value) {
    if (empty() && dim_ == 0 && Rows == Eigen::Dynamic) {
      dim_ = static_cast<int>(value.size());
      if (dim_ > 0 && reserved_ticks_ > 0) {
        data_.reserve(static_cast<std::size_t>(reserved_ticks_) * static_cast<std::size_t>(dim_));
      }
    }
    SKEIN_ASSERT(value.size() == dim_, "every vector of a track has the track's size");
    if (dim_ == 0) {
      ++count_;  // zero-size vectors (an agent without controls) still count ticks
      return;
    }
    data_.insert(data_.end(), value.data(), value.data() + dim_);
  }

  // The values of the ticks from `first` on, tick after tick: a part of the track to
  // send whole (a process of a shared run sends its agents' ticks to process 0).
  const double* data_from(int first) const {
    SKEIN_ASSERT(first >= 0 && first <= size(), "a track's tick index is in range");
    return data_.data() + offset(first);
  }
  // Appends `ticks` ticks from values laid out as data_from gives them, copied byte for
  // byte: they may sit anywhere in a message, aligned or not. The track's size must have
  // been fixed at construction (a track of zero-size vectors counts the ticks).
  void append_raw(const void* values, int ticks) {
    SKEIN_ASSERT(ticks >= 0, "a track appends a non-negative number of ticks");
    if (dim_ == 0) {
      count_ += ticks;
      return;
    }
    const std::size_t old_size = data_.size();
    data_.resize(old_size + offset(ticks));
    if (ticks > 0) std::memcpy(data_.data() + old_size, values, offset(ticks) * sizeof(double));
  }

  View operator[](int tick) const {
    SKEIN_ASSERT(tick >= 0 && tick < size(), "a track's tick index is in range");
    return View(data_.data() + offset(tick), dim_);
  }
  MutableView operator[](int tick) {
    SKEIN_ASSERT(tick >= 0 && tick < size(), "a track's tick index is in range");
    return MutableView(data_.data() + offset(tick), dim_);
  }
  View front() const { return (*this)[0]; }
  View back() const { return (*this)[size() - 1]; }

  // The whole track as a dim x size matrix, one tick per column.
  Eigen::Map<const Eigen::Matrix<double, Rows, Eigen::Dynamic>> matrix() const {
    return {data_.data(), dim_, size()};
  }

  // Bytes the track holds on the heap (its capacity, not only its size).
  std::size_t heap_bytes() const { return data_.capacity() * sizeof(double); }

  // The same vectors at the same ticks (exact, as a determinism check wants).
  bool operator==(const BasicTrack& other) const {
    return dim_ == other.dim_ && size() == other.size() && data_ == other.data_;
  }

 private:
  std::size_t offset(int tick) const {
    return static_cast<std::size_t>(tick) * static_cast<std::size_t>(dim_);
  }

  int dim_ = Rows == Eigen::Dynamic ? 0 : Rows;
  int count_ = 0;  // ticks of a track of zero-size vectors, which hold no data
  int reserved_ticks_ = 0;
  std::vector<double> data_;
};

using Track = BasicTrack<Eigen::Dynamic>;  // states, controls
using PositionTrack = BasicTrack<3>;       // positions_m

}  // namespace skein
