#pragma once
// Wire: the byte format in which the DMPC loop's processes exchange decisions and
// predictions (transport.hpp). Internal to the loop; both ends are the same build of
// skein, so values travel as their bytes (doubles bit for bit: a run shared by several
// processes must give the very numbers one process gives).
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

}  // namespace skein::wire
