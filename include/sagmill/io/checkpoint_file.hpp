#pragma once
// A versioned, checksummed binary container for restart files.
//
// Layout (little-endian):
//   magic "SAGMILL-CKPT\0\0\0\0" (16 bytes), u32 container version, u32 section count,
//   u64 payload bytes, u64 FNV-1a of the payload, then the payload: per section a
//   u32 name length, the name, u64 data length, the data.
// The producer's identity (kind of state, its format version, toolkit version, config
// hash) is stored as ordinary sections by the writer of the state, so the container
// stays generic. Files are written atomically; a truncated, corrupt or foreign file is
// refused with an InputError that says which. A valid checksum proves no more than that
// the bytes are what some writer wrote: the readers of the states check every section as
// untrusted input (dem/engine/state_bytes.hpp; docs/security.md).
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sagmill::io {

class CheckpointFile {
 public:
  /// Adds a named section of raw bytes; names are unique.
  void put(const std::string& name, std::string bytes);
  /// Adds a section holding a contiguous array of trivially copyable values.
  template <typename T>
  void put_array(const std::string& name, const std::vector<T>& values) {
    put(name, std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T)));
  }
  void put_string(const std::string& name, const std::string& text) { put(name, text); }
  void put_u64(const std::string& name, std::uint64_t value);
  void put_f64(const std::string& name, double value);

  bool has(const std::string& name) const { return sections_.count(name) != 0; }
  /// The section names, sorted (to copy or inspect a file).
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [name, bytes] : sections_)
      out.push_back(name);
    return out;
  }
  /// InputError naming the section when absent.
  const std::string& get(const std::string& name) const;
  /// Where the file came from (its path, or what parse() was given), for messages.
  const std::string& source() const { return source_; }
  template <typename T>
  std::vector<T> get_array(const std::string& name) const {
    const std::string& bytes = get(name);
    if (bytes.size() % sizeof(T) != 0) bad_size(name, bytes.size(), sizeof(T));
    std::vector<T> out(bytes.size() / sizeof(T));
    if (!out.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
    return out;
  }
  std::uint64_t get_u64(const std::string& name) const;
  double get_f64(const std::string& name) const;

  /// Serialises and writes atomically.
  void write(const std::filesystem::path& path) const;
  /// Reads and verifies magic, version, sizes and checksum.
  static CheckpointFile read(const std::filesystem::path& path);
  /// The same from bytes in memory; `source` names them in messages.
  static CheckpointFile parse(std::string_view bytes, const std::string& source);
  std::string serialize() const;

  static constexpr std::uint32_t kContainerVersion = 1;

 private:
  [[noreturn]] void bad_size(const std::string& name, std::size_t bytes, std::size_t elem) const;
  std::map<std::string, std::string> sections_;
  std::string source_ = "checkpoint";
};

}  // namespace sagmill::io
