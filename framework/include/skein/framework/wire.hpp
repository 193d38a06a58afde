#pragma once
// Wire: the byte format in which the processes of a shared run (transport.hpp) exchange
// decisions and predictions, and in which a controller carries its state to another
// process (Controller::save_state). Both ends are the same build of skein, so values
// travel as their bytes (doubles bit for bit: a run shared by several processes must
// give the very numbers one process gives); it is not a file format.
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/error.hpp"

namespace skein::wire {

class Writer {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void put(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    bytes_.append(text);
  }
  template <typename Derived>
  void put_matrix(const Eigen::PlainObjectBase<Derived>& matrix) {
    put(static_cast<std::int64_t>(matrix.rows()));
    put(static_cast<std::int64_t>(matrix.cols()));
    if (matrix.size() > 0) {
      bytes_.append(reinterpret_cast<const char*>(matrix.data()),
                    sizeof(double) * static_cast<std::size_t>(matrix.size()));
    }
  }
  // `size` bytes from `data` as they are, without their size (the reader knows it).
  void put_raw(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  void put_strings(const std::vector<std::string>& texts) {
    put(static_cast<std::uint64_t>(texts.size()));
    for (const auto& text : texts) put(text);
  }

  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  std::string get_string() {
    const auto size = get<std::uint64_t>();
    return std::string(take(size), size);
  }
  template <typename Matrix>
  Matrix get_matrix() {
    const auto rows = get<std::int64_t>();
    const auto cols = get<std::int64_t>();
    Matrix matrix(rows, cols);
    const auto size = sizeof(double) * static_cast<std::size_t>(rows * cols);
    if (size > 0) std::memcpy(matrix.data(), take(size), size);
    return matrix;
  }
  std::vector<std::string> get_strings() {
    std::vector<std::string> texts(get<std::uint64_t>());
    for (auto& text : texts) text = get_string();
    return texts;
  }
  // The next `size` bytes, where they are in the message (aligned or not: copy them out
  // with memcpy); valid while the message is.
  const char* get_raw(std::size_t size) { return take(size); }
  bool done() const { return position_ == bytes_.size(); }

 private:
  const char* take(std::size_t size) {
    // Both ends run the same code, so a short message is a bug, not bad input.
    SKEIN_ASSERT(size <= bytes_.size() - position_, "transport message ends early");
    const char* at = bytes_.data() + position_;
    position_ += size;
    return at;
  }

  std::string_view bytes_;
  std::size_t position_ = 0;
};

// Codecs: a record's fields listed once, in a function template over `io`, serve both
// directions. `Put` writes each field it is handed, `Get` reads each into the field it
// is handed, in the same order:
//
//   template <class Io, class S>  // S: SolveResult or const SolveResult
//   void transfer(Io& io, S& solve) { io(solve.status); io(solve.best); ... }
//
// An optional travels as a flag and then its value; a list as its size and then each
// item; a matrix as its rows, columns and values; a trivially copyable value as its
// bytes; any other struct through the `transfer` overload found for it by argument-
// dependent lookup.
class Put {
 public:
  explicit Put(Writer& out) : out_(out) {}
  template <typename T>
  void operator()(const T& value) {
    if constexpr (std::is_same_v<T, std::string>) {
      out_.put(value);
    } else if constexpr (std::is_trivially_copyable_v<T>) {
      out_.put(value);
    } else {
      transfer(*this, value);
    }
  }
  template <typename S, int R, int C, int O, int MR, int MC>
  void operator()(const Eigen::Matrix<S, R, C, O, MR, MC>& matrix) {
    out_.put_matrix(matrix);
  }
  template <typename T>
  void operator()(const std::optional<T>& value) {
    out_.put(value.has_value());
    if (value) (*this)(*value);
  }
  template <typename T>
  void operator()(const std::vector<T>& items) {
    out_.put(static_cast<std::uint64_t>(items.size()));
    for (const T& item : items) (*this)(item);
  }
  // Only a matrix's column count (its rows stay behind): for the stub of a broadcast
  // whose states another process holds.
  template <typename Derived>
  void columns(const Eigen::PlainObjectBase<Derived>& matrix) {
    out_.put(static_cast<int>(matrix.cols()));
  }

 private:
  Writer& out_;
};

class Get {
 public:
  explicit Get(Reader& in) : in_(in) {}
  template <typename T>
  void operator()(T& value) {
    if constexpr (std::is_same_v<T, std::string>) {
      value = in_.get_string();
    } else if constexpr (std::is_trivially_copyable_v<T>) {
      value = in_.get<T>();
    } else {
      transfer(*this, value);
    }
  }
  template <typename S, int R, int C, int O, int MR, int MC>
  void operator()(Eigen::Matrix<S, R, C, O, MR, MC>& matrix) {
    matrix = in_.get_matrix<Eigen::Matrix<S, R, C, O, MR, MC>>();
  }
  template <typename T>
  void operator()(std::optional<T>& value) {
    value.reset();
    if (!in_.get<bool>()) return;
    T item;
    (*this)(item);
    value = std::move(item);
  }
  template <typename T>
  void operator()(std::vector<T>& items) {
    items.resize(in_.get<std::uint64_t>());
    for (T& item : items) (*this)(item);
  }
  template <typename Derived>
  void columns(Eigen::PlainObjectBase<Derived>& matrix) {
    matrix.resize(0, in_.get<int>());
  }

 private:
  Reader& in_;
};

}  // namespace skein::wire
