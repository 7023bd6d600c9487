#include "sagmill/io/checkpoint_file.hpp"

#include <cstring>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"

namespace sagmill::io {
namespace {

constexpr char kMagic[16] = {'S', 'A', 'G', 'M', 'I',  'L',  'L',  '-',
                             'C', 'K', 'P', 'T', '\0', '\0', '\0', '\0'};
constexpr std::size_t kHeaderBytes = 16 + 4 + 4 + 8 + 8;

template <typename T>
void append(std::string& out, T value) {
  char buf[sizeof(T)];
  std::memcpy(buf, &value, sizeof(T));
  out.append(buf, sizeof(T));
}

template <typename T>
T take(std::string_view bytes, std::size_t& pos, const std::string& source) {
  if (pos + sizeof(T) > bytes.size()) {
    throw InputError(source + ": checkpoint is truncated (at byte " + std::to_string(pos) + ")");
  }
  T value;
  std::memcpy(&value, bytes.data() + pos, sizeof(T));
  pos += sizeof(T);
  return value;
}

// A section name of the file for a message: untrusted bytes of any length, so cut and with
// anything but printable ASCII shown as '?'.
std::string shown(std::string_view name) {
  std::string out;
  for (const char c : name.substr(0, 80))
    out += c >= ' ' && c <= '~' ? c : '?';
  return name.size() > 80 ? out + "..." : out;
}

}  // namespace

void CheckpointFile::put(const std::string& name, std::string bytes) {
  if (!sections_.emplace(name, std::move(bytes)).second) {
    throw std::logic_error("checkpoint section '" + name + "' written twice");
  }
}

void CheckpointFile::put_u64(const std::string& name, std::uint64_t value) {
  std::string s;
  append(s, value);
  put(name, std::move(s));
}

void CheckpointFile::put_f64(const std::string& name, double value) {
  std::string s;
  append(s, value);
  put(name, std::move(s));
}

const std::string& CheckpointFile::get(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) {
    throw InputError(source_ + ": checkpoint has no section '" + name +
                     "' (written by an incompatible version?)");
  }
  return it->second;
}

void CheckpointFile::bad_size(const std::string& name, std::size_t bytes, std::size_t elem) const {
  throw InputError(source_ + ": checkpoint section '" + name + "' has " + std::to_string(bytes) +
                   " bytes, not a multiple of " + std::to_string(elem));
}

std::uint64_t CheckpointFile::get_u64(const std::string& name) const {
  const std::string& s = get(name);
  if (s.size() != 8) bad_size(name, s.size(), 8);
  std::size_t pos = 0;
  return take<std::uint64_t>(s, pos, source_);
}

double CheckpointFile::get_f64(const std::string& name) const {
  const std::string& s = get(name);
  if (s.size() != 8) bad_size(name, s.size(), 8);
  std::size_t pos = 0;
  return take<double>(s, pos, source_);
}

std::string CheckpointFile::serialize() const {
  std::string payload;
  for (const auto& [name, data] : sections_) {
    append<std::uint32_t>(payload, static_cast<std::uint32_t>(name.size()));
    payload += name;
    append<std::uint64_t>(payload, data.size());
    payload += data;
  }
  std::string out(kMagic, sizeof kMagic);
  append<std::uint32_t>(out, kContainerVersion);
  append<std::uint32_t>(out, static_cast<std::uint32_t>(sections_.size()));
  append<std::uint64_t>(out, payload.size());
  append<std::uint64_t>(out, fnv1a64(payload));
  return out + payload;
}

void CheckpointFile::write(const std::filesystem::path& path) const {
  write_file_atomically(path, serialize());
}

CheckpointFile CheckpointFile::parse(std::string_view bytes, const std::string& source) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw InputError(source + ": not a sagmill checkpoint (bad magic)");
  }
  if (bytes.size() < kHeaderBytes) throw InputError(source + ": checkpoint header is truncated");
  std::size_t pos = sizeof kMagic;
  const auto version = take<std::uint32_t>(bytes, pos, source);
  if (version != kContainerVersion) {
    throw InputError(source + ": checkpoint container version " + std::to_string(version) +
                     " is not supported (this build reads version " +
                     std::to_string(kContainerVersion) + ")");
  }
  const auto count = take<std::uint32_t>(bytes, pos, source);
  const auto payload_bytes = take<std::uint64_t>(bytes, pos, source);
  const auto checksum = take<std::uint64_t>(bytes, pos, source);
  if (bytes.size() - kHeaderBytes != payload_bytes) {
    throw InputError(source + ": checkpoint is truncated or padded (" +
                     std::to_string(bytes.size() - kHeaderBytes) + " payload bytes, header says " +
                     std::to_string(payload_bytes) + ")");
  }
  const std::string_view payload = bytes.substr(kHeaderBytes);
  if (fnv1a64(payload) != checksum) {
    throw InputError(source + ": checkpoint checksum mismatch (the file is corrupt)");
  }
  CheckpointFile file;
  file.source_ = source;
  // Every section takes at least its two lengths: a count beyond that cannot be true (and
  // is refused before the loop, whatever the bytes after it say).
  constexpr std::size_t kMinSection = sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (count > payload.size() / kMinSection) {
    throw InputError(source + ": checkpoint header says " + std::to_string(count) +
                     " sections, more than its " + std::to_string(payload.size()) +
                     " payload bytes can hold");
  }
  std::size_t p = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto name_len = take<std::uint32_t>(payload, p, source);
    if (name_len > payload.size() - p) {
      throw InputError(source + ": checkpoint is malformed (section " + std::to_string(i) +
                       ": a name of " + std::to_string(name_len) + " bytes, " +
                       std::to_string(payload.size() - p) + " remain)");
    }
    std::string name(payload.substr(p, name_len));
    p += name_len;
    const auto data_len = take<std::uint64_t>(payload, p, source);
    if (data_len > payload.size() - p) {
      throw InputError(source + ": checkpoint is malformed (section '" + shown(name) +
                       "': " + std::to_string(data_len) + " bytes, " +
                       std::to_string(payload.size() - p) + " remain)");
    }
    std::string data(payload.substr(p, static_cast<std::size_t>(data_len)));
    p += static_cast<std::size_t>(data_len);
    // A second section of one name would be ignored: which one a reader sees must not
    // depend on that.
    if (!file.sections_.emplace(name, std::move(data)).second) {
      throw InputError(source + ": checkpoint section '" + shown(name) + "' appears twice");
    }
  }
  if (p != payload.size()) throw InputError(source + ": checkpoint has trailing bytes");
  return file;
}

CheckpointFile CheckpointFile::read(const std::filesystem::path& path) {
  return parse(read_file(path, 64ull << 30), path.string());
}

}  // namespace sagmill::io
