#pragma once
// The raw-byte helpers every class's checkpoint code shares: sections of trivially
// copyable arrays, and flat length-prefixed byte strings for the walls' states. A
// restored state must continue bit-identically, so values travel as their bytes.
//
// A checkpoint is untrusted input (docs/security.md): its checksum proves only that the
// bytes are what some writer wrote. So every read goes through StateReader or ByteReader,
// which check each length against the bytes the section actually holds before anything
// is allocated, and every error names the file, the section, the value and the bound.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "sagmill/io/checkpoint_file.hpp"
#include "sagmill/io/csv.hpp"
#include "sagmill/io/error.hpp"

namespace sagmill::dem::detail {

// 2: the neighbour list without its derived reaction index (rebuilt on restore); format 1
// files, which also hold it, still restore.
inline constexpr std::uint64_t kStateFormat = 2;
inline bool supported_format(std::uint64_t format) {
  return format == 1 || format == 2;
}

/// A number for a message: the shortest text that reads back as the same double.
inline std::string num(double v) {
  return io::format_double(v);
}

template <class C>
inline void put_raw(io::CheckpointFile& f, const std::string& name, const C& values) {
  using T = typename C::value_type;
  static_assert(std::is_trivially_copyable_v<T>);
  f.put(name, std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)));
}

/// Reads the sections of one checkpoint, each checked against what it holds.
class StateReader {
 public:
  explicit StateReader(const io::CheckpointFile& f) : f_(f) {}

  const io::CheckpointFile& file() const { return f_; }
  bool has(const std::string& name) const { return f_.has(name); }
  /// InputError "FILE: checkpoint section 'NAME': WHAT".
  [[noreturn]] void fail(const std::string& name, const std::string& what) const {
    throw InputError(f_.source() + ": checkpoint section '" + name + "': " + what);
  }
  /// The section's bytes (InputError naming the file and the section when absent).
  const std::string& bytes(const std::string& name) const {
    if (!f_.has(name)) {
      throw InputError(f_.source() + ": checkpoint has no section '" + name +
                       "' (written by an incompatible version?)");
    }
    return f_.get(name);
  }

  std::uint64_t u64(const std::string& name) const { return scalar<std::uint64_t>(name); }
  double f64(const std::string& name) const { return scalar<double>(name); }
  /// A u64 of at most `max` (`what_max` says what the bound is).
  std::uint64_t u64_at_most(const std::string& name, std::uint64_t max,
                            const std::string& what_max) const {
    const std::uint64_t v = u64(name);
    if (v > max) {
      fail(name, std::to_string(v) + " exceeds " + std::to_string(max) + " (" + what_max + ")");
    }
    return v;
  }
  /// A flag saved as 0 or 1.
  bool flag(const std::string& name) const {
    const std::uint64_t v = u64(name);
    if (v > 1) fail(name, std::to_string(v) + " is not a flag (0 or 1)");
    return v != 0;
  }
  /// A finite double in [lo, hi]; `unit` (" s") for the message.
  double f64_in(const std::string& name, double lo, double hi, const std::string& unit = "") const {
    const double v = f64(name);
    if (!(std::isfinite(v) && v >= lo && v <= hi)) {
      fail(name, "is " + num(v) + unit + ", not a finite value in [" + num(lo) + ", " + num(hi) +
                     "]" + unit);
    }
    return v;
  }

  /// A finite double >= lo.
  double f64_at_least(const std::string& name, double lo, const std::string& unit = "") const {
    const double v = f64(name);
    if (!(std::isfinite(v) && v >= lo)) {
      fail(name, "is " + num(v) + unit + "; it must be finite and >= " + num(lo) + unit);
    }
    return v;
  }
  /// A finite double > 0.
  double f64_positive(const std::string& name, const std::string& unit = "") const {
    const double v = f64(name);
    if (!(std::isfinite(v) && v > 0.0)) {
      fail(name, "is " + num(v) + unit + "; it must be finite and > 0");
    }
    return v;
  }
  /// A finite double.
  double f64_finite(const std::string& name, const std::string& unit = "") const {
    const double v = f64(name);
    if (!std::isfinite(v)) fail(name, "is " + num(v) + unit + "; it must be finite");
    return v;
  }

  /// Elements of T the section holds (InputError unless its bytes are a multiple).
  template <class T>
  std::size_t count(const std::string& name) const {
    const std::string& b = bytes(name);
    if (b.size() % sizeof(T) != 0) {
      fail(name, std::to_string(b.size()) + " bytes, not a multiple of " +
                     std::to_string(sizeof(T)) + " (one element)");
    }
    return b.size() / sizeof(T);
  }
  /// The whole section into `out`, which must then hold exactly `expected` elements: the
  /// length is checked before `out` is resized.
  template <class C>
  void array(const std::string& name, C& out, std::size_t expected,
             const std::string& what_expected) const {
    using T = typename C::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t n = count<T>(name);
    if (n != expected) {
      fail(name, "holds " + std::to_string(n) + " elements, not " + std::to_string(expected) +
                     " (" + what_expected + ")");
    }
    copy(name, out, n);
  }
  /// The whole section into `out`, as many elements as it holds.
  template <class C>
  void array(const std::string& name, C& out) const {
    using T = typename C::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    copy(name, out, count<T>(name));
  }
  /// The whole section into `out`, of at most `max` elements.
  template <class C>
  void array_at_most(const std::string& name, C& out, std::size_t max,
                     const std::string& what_max) const {
    using T = typename C::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t n = count<T>(name);
    if (n > max) {
      fail(name, "holds " + std::to_string(n) + " elements, more than " + std::to_string(max) +
                     " (" + what_max + ")");
    }
    copy(name, out, n);
  }

 private:
  template <class T>
  T scalar(const std::string& name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::string& b = bytes(name);
    if (b.size() != sizeof(T)) {
      fail(name, std::to_string(b.size()) + " bytes, not " + std::to_string(sizeof(T)));
    }
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
  }
  template <class C>
  void copy(const std::string& name, C& out, std::size_t n) const {
    using T = typename C::value_type;
    const std::string& b = bytes(name);
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), b.data(), n * sizeof(T));
  }

  const io::CheckpointFile& f_;
};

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

// Reads what a ByteWriter wrote; every length is checked against the bytes that remain
// before anything is allocated. Errors say what `what` (the wall) holds and where; the
// engine adds the file and the section.
class ByteReader {
 public:
  ByteReader(const std::string& s, std::string what) : s_(s), what_(std::move(what)) {}
  template <class T>
  T scalar(const char* field) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (s_.size() - at_ < sizeof(T)) {
      fail(std::string(field) + ": " + std::to_string(sizeof(T)) + " bytes needed at byte " +
           std::to_string(at_) + ", " + std::to_string(s_.size() - at_) + " remain");
    }
    T v;
    std::memcpy(&v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class C>
  void array(const char* field, C& out) {
    using T = typename C::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    const auto n = scalar<std::uint64_t>(field);
    if (n > (s_.size() - at_) / sizeof(T)) {
      fail(std::string(field) + ": " + std::to_string(n) + " elements of " +
           std::to_string(sizeof(T)) + " bytes, " + std::to_string(s_.size() - at_) +
           " bytes remain");
    }
    out.resize(n);
    if (n > 0) std::memcpy(out.data(), s_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void finish() const {
    if (at_ != s_.size()) {
      fail(std::to_string(s_.size() - at_) + " bytes left over after the last field");
    }
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw InputError("the state of " + what_ + " does not match: " + why);
  }

 private:
  const std::string& s_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace sagmill::dem::detail
