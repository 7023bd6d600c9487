#pragma once
// The raw-byte helpers every class's checkpoint code shares: sections of trivially
// copyable arrays, and flat length-prefixed byte strings for the walls' states. A
// restored state must continue bit-identically, so values travel as their bytes.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem::detail {

// 2: the neighbour list without its derived reaction index (rebuilt on restore); format 1
// files, which also hold it, still restore.
inline constexpr std::uint64_t kStateFormat = 2;
inline bool supported_format(std::uint64_t format) {
  return format == 1 || format == 2;
}

template <class C>
inline void put_raw(io::CheckpointFile& f, const std::string& name, const C& values) {
  using T = typename C::value_type;
  static_assert(std::is_trivially_copyable_v<T>);
  f.put(name, std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)));
}

template <class C>
inline void get_raw(const io::CheckpointFile& f, const std::string& name, C& out) {
  using T = typename C::value_type;
  static_assert(std::is_trivially_copyable_v<T>);
  const std::string& bytes = f.get(name);
  if (bytes.size() % sizeof(T) != 0) {
    throw InputError("checkpoint: section '" + name + "' has " + std::to_string(bytes.size()) +
                     " bytes, not a multiple of " + std::to_string(sizeof(T)));
  }
  out.resize(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
}

// A flat byte string of length-prefixed arrays and scalars (wall states).
class ByteWriter {
 public:
  template <class T>
  void scalar(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    s_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class C>
  void array(const C& values) {
    using T = typename C::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    scalar(static_cast<std::uint64_t>(values.size()));
    s_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  std::string str() const { return s_; }

 private:
  std::string s_;
};

class ByteReader {
 public:
  ByteReader(const std::string& s, std::string what) : s_(s), what_(std::move(what)) {}
  template <class T>
  T scalar() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class C>
  void array(C& out) {
    using T = typename C::value_type;
    const auto n = scalar<std::uint64_t>();
    if (n > (s_.size() - at_) / sizeof(T)) fail();
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), s_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void finish() const {
    if (at_ != s_.size()) fail();
  }

 private:
  void need(std::size_t n) const {
    if (s_.size() - at_ < n) fail();
  }
  [[noreturn]] void fail() const {
    throw InputError("checkpoint: the state of " + what_ + " is truncated or does not match");
  }
  const std::string& s_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace sagmill::dem::detail
