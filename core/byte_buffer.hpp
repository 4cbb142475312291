#pragma once
// Plain data as bytes, for the messages between ranks (core/mpi_context.hpp): values and
// arrays of trivially copyable types appended to a buffer and read back in the same order.
// Both sides run the same build on the same kind of machine (one MPI job), so the bytes are
// the values' own: doubles travel exactly.
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace fdem::core {

class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes.insert(bytes.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_array(std::span<const T> v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(v.size()));
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes.insert(bytes.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<char> bytes;
};

class ByteReader {
 public:
  explicit ByteReader(std::span<const char> b) : b_(b) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <class T>
  void get_array(std::vector<T>& out) {
    const auto n = static_cast<std::size_t>(get<std::uint64_t>());
    out.resize(n);
    if (n) std::memcpy(out.data(), take(n * sizeof(T)), n * sizeof(T));
  }
  bool done() const { return pos_ == b_.size(); }

 private:
  const char* take(std::size_t n) {
    if (pos_ + n > b_.size()) throw std::runtime_error("ByteReader: message too short");
    const char* p = b_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::span<const char> b_;
  std::size_t pos_ = 0;
};

}  // namespace fdem::core
