#include "sagmill/sweep/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "sagmill/io/atomic_file.hpp"
#include "sagmill/io/error.hpp"
#include "sagmill/io/provenance.hpp"
#include "sagmill/sweep/case_json.hpp"

namespace sagmill::sweep {
namespace {

using nlohmann::json;

std::string errno_text() {
  return std::strerror(errno);
}

[[noreturn]] void io_failure(const std::string& what, const std::filesystem::path& path) {
  throw std::runtime_error("journal " + path.string() + ": cannot " + what + ": " + errno_text());
}

void write_all(int fd, std::string_view data, const std::filesystem::path& path) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      io_failure("write", path);
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void sync_folder_of(const std::filesystem::path& path) {
  const auto parent = path.parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) io_failure("open its folder " + dir + " to sync it", path);
  const int rc = ::fsync(dfd);
  ::close(dfd);
  if (rc != 0) io_failure("sync its folder " + dir, path);
}

std::string read_fd(int fd, const std::filesystem::path& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) io_failure("stat", path);
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::pread(fd, text.data() + got, text.size() - got, static_cast<off_t>(got));
    if (n < 0) {
      if (errno == EINTR) continue;
      io_failure("read", path);
    }
    if (n == 0) break;  // shrank while reading
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

bool parse_line(std::string_view line, json& out) {
  out = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  return !out.is_discarded();
}

std::string at(const std::string& source, std::size_t line_no) {
  return source + ":" + std::to_string(line_no) + ": ";
}

JournalContents parse_journal(std::string_view text, const std::string& source) {
  struct Line {
    std::string_view text;
    std::size_t end = 0;  // offset just past its '\n'
  };
  std::vector<Line> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string_view::npos) break;  // a fragment without '\n': torn
    lines.push_back({text.substr(pos, nl - pos), nl + 1});
    pos = nl + 1;
  }
  const bool torn_fragment = pos < text.size();

  std::vector<json> parsed(lines.size());
  std::size_t complete = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (parse_line(lines[i].text, parsed[i])) continue;
    if (i + 1 == lines.size() && !torn_fragment) {
      complete = i;  // the last line, unparsable: a torn write (or garbage after a crash)
      break;
    }
    throw InputError(at(source, i + 1) + "corrupt journal line (not valid JSON" +
                     std::string(lines[i].text.empty() ? ": empty line" : "") +
                     "); only the last line may be torn, so the journal cannot be trusted");
  }

  JournalContents out;
  out.complete_bytes = complete == 0 ? 0 : lines[complete - 1].end;
  out.torn_bytes = text.size() - out.complete_bytes;
  if (complete == 0) return out;

  const json& h = parsed[0];
  if (!h.is_object() || !h.contains("kind") || h["kind"] != kJournalKind) {
    throw InputError(at(source, 1) +
                     "not a sagmill sweep journal (the first line has no \"kind\": \"" +
                     std::string(kJournalKind) + "\")");
  }
  if (!h.contains("format") || !h["format"].is_number_integer() ||
      h["format"].get<std::int64_t>() != kJournalFormat) {
    throw InputError(at(source, 1) + "journal format " +
                     (h.contains("format")
                          ? h["format"].dump(-1, ' ', false, json::error_handler_t::replace)
                          : std::string("(missing)")) +
                     "; this sagmill reads format " + std::to_string(kJournalFormat));
  }
  if (!h.contains("config_hash") || !h["config_hash"].is_string()) {
    throw InputError(at(source, 1) + "journal header: key 'config_hash' missing or not a string");
  }
  out.config_hash = h["config_hash"].get<std::string>();

  std::map<std::string, std::pair<std::size_t, std::size_t>> seen;  // key -> (index, line)
  for (std::size_t i = 1; i < complete; ++i) {
    const json& j = parsed[i];
    const std::size_t line_no = i + 1;
    if (!j.is_object() || !j.contains("kind") || j["kind"] != "case") {
      throw InputError(at(source, line_no) + "expected a case record ({\"kind\": \"case\", ...})");
    }
    CaseResult r;
    try {
      r = case_from_json(j);
    } catch (const InputError& e) {
      throw InputError(at(source, line_no) + e.what());
    }
    const std::string key = r.c.key();
    const auto it = seen.find(key);
    if (it == seen.end()) {
      seen.emplace(key, std::make_pair(out.cases.size(), line_no));
      out.cases.push_back(std::move(r));
      continue;
    }
    const CaseResult& first = out.cases[it->second.first];
    const std::string d = first_difference(first, r);
    if (!d.empty()) {
      throw InputError(source + ": inconsistent journal: case " + key + " is recorded at line " +
                       std::to_string(it->second.second) + " and at line " +
                       std::to_string(line_no) + " with different results (first difference: " + d +
                       ")");
    }
  }
  return out;
}

}  // namespace

std::string journal_header_line(const std::string& config_hash) {
  json h = {{"kind", kJournalKind},
            {"format", kJournalFormat},
            {"config_hash", config_hash},
            {"generator", io::provenance_json("sag_sweep", config_hash)}};
  return h.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string journal_case_line(const CaseResult& result) {
  json j = case_to_json(result);
  j["kind"] = "case";
  // Bytes of the strings (reason, note) that are not UTF-8 become U+FFFD: JSON is UTF-8.
  return j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

JournalContents Journal::load(const std::filesystem::path& path) {
  return parse_journal(io::read_file(path), path.string());
}

std::vector<CaseResult> Journal::read(const std::filesystem::path& path,
                                      const std::string& expected_hash) {
  JournalContents c = load(path);
  if (!c.config_hash.empty() && c.config_hash != expected_hash) {
    throw InputError("journal " + path.string() + " was written for config_hash " + c.config_hash +
                     ", not for the expected config_hash " + expected_hash);
  }
  return std::move(c.cases);
}

Journal::Journal(std::filesystem::path path, std::string config_hash, int fd)
    : path_(std::move(path)), config_hash_(std::move(config_hash)), fd_(fd) {}

Journal::Journal(Journal&& other) noexcept
    : path_(std::move(other.path_)),
      config_hash_(std::move(other.config_hash_)),
      fd_(std::exchange(other.fd_, -1)),
      cases_(std::move(other.cases_)),
      by_key_(std::move(other.by_key_)),
      size_(other.size_),
      dropped_bytes_(other.dropped_bytes_) {}

Journal& Journal::operator=(Journal&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    config_hash_ = std::move(other.config_hash_);
    fd_ = std::exchange(other.fd_, -1);
    cases_ = std::move(other.cases_);
    by_key_ = std::move(other.by_key_);
    size_ = other.size_;
    dropped_bytes_ = other.dropped_bytes_;
  }
  return *this;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

Journal Journal::open(const std::filesystem::path& path, const std::string& config_hash) {
  if (path.empty()) throw std::runtime_error("Journal::open: empty path");
  if (config_hash.empty()) throw std::logic_error("Journal::open: empty config hash");
  const auto parent = path.parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);

  bool created = true;
  int fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0 && errno == EEXIST) {
    created = false;
    fd = ::open(path.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  }
  if (fd < 0) io_failure("open", path);
  Journal j(path, config_hash, fd);  // closes fd on any throw below
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      throw InputError("journal " + path.string() +
                       " is open in another process (a sweep writing to the same output?)");
    }
    io_failure("lock", path);
  }

  JournalContents c = parse_journal(read_fd(fd, path), path.string());
  if (!c.config_hash.empty() && c.config_hash != config_hash) {
    throw InputError("journal " + path.string() + " was written by a sweep with config_hash " +
                     c.config_hash + ", but this sweep has config_hash " + config_hash +
                     ": write to another output folder, or run the config that made it");
  }
  j.dropped_bytes_ = c.torn_bytes;
  if (c.torn_bytes > 0) {
    if (::ftruncate(fd, static_cast<off_t>(c.complete_bytes)) != 0) {
      io_failure("cut off its torn last line", path);
    }
    if (::fsync(fd) != 0) io_failure("sync", path);
  }
  j.size_ = c.complete_bytes;
  if (c.config_hash.empty()) {  // new, empty, or only a torn header
    const std::string header = journal_header_line(config_hash);
    write_all(fd, header, path);
    if (::fsync(fd) != 0) io_failure("sync", path);
    j.size_ = header.size();
    created = true;
  }
  if (created) sync_folder_of(path);

  j.cases_ = std::move(c.cases);
  for (std::size_t i = 0; i < j.cases_.size(); ++i)
    j.by_key_.emplace(j.cases_[i].c.key(), i);
  return j;
}

const CaseResult* Journal::find(const std::string& key) const {
  const auto it = by_key_.find(key);
  return it == by_key_.end() ? nullptr : &cases_[it->second];
}

bool Journal::append(const CaseResult& result) {
  if (fd_ < 0) throw std::logic_error("Journal::append on a moved-from journal");
  const std::string key = result.c.key();
  if (const CaseResult* old = find(key)) {
    const std::string d = first_difference(*old, result);
    if (d.empty()) return false;
    throw InputError("journal " + path_.string() + ": case " + key +
                     " is already recorded with a different result (first difference: " + d + ")");
  }
  const std::string line = journal_case_line(result);
  ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size())) {
    // A short or failed write (disk full, signal): finish it, or cut it off again.
    const int saved = errno;
    if (n < 0 && saved == EINTR) n = 0;
    bool ok = false;
    std::string why = n < 0 ? std::strerror(saved) : std::string("short write");
    if (n >= 0) {
      try {
        write_all(fd_, std::string_view(line).substr(static_cast<std::size_t>(n)), path_);
        ok = true;
      } catch (const std::runtime_error&) {
        why = std::strerror(errno);  // the reason the rest could not be written (ENOSPC, …)
      }
    }
    if (!ok) {
      if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) {
        // Cannot cut it off: the torn line stays, and the next open drops it.
      }
      throw std::runtime_error("journal " + path_.string() + ": cannot write case " + key + ": " +
                               why);
    }
  }
  if (::fsync(fd_) != 0) io_failure("sync", path_);
  size_ += line.size();
  by_key_.emplace(key, cases_.size());
  cases_.push_back(result);
  return true;
}

}  // namespace sagmill::sweep
