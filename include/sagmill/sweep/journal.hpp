#pragma once
// The sweep's durable journal: an append-only JSON-lines file that records each finished
// case the moment it finishes, so an interrupted sweep (SIGKILL, node failure, job time
// limit) resumes where it stopped and loses at most the case being written.
//
// Layout: one JSON object per line, '\n'-terminated.
//   line 1:  {"kind":"sagmill sweep journal","format":1,"config_hash":"fnv1a64:…",
//             "generator":{…io::provenance_json("sag_sweep", config_hash)…}}
//   line 2…: {"kind":"case", …the keys of case_to_json…}
// Each case line is written with one write() on an O_APPEND descriptor and fsync'd before
// append() returns. A torn last line (no trailing newline, or not parsable JSON: a write
// cut short by a crash) is dropped on reading, and cut off the file before the next
// append. Anything else that is wrong (a corrupt line before the last, a header of another
// kind, a record with a missing key) is an InputError naming the file and the line.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sagmill/sweep/case_result.hpp"

namespace sagmill::sweep {

/// "sagmill sweep journal": the header's "kind".
inline constexpr const char* kJournalKind = "sagmill sweep journal";
/// The header's "format"; a journal of another format is refused.
inline constexpr int kJournalFormat = 1;

/// What a journal file holds.
struct JournalContents {
  std::string config_hash;         ///< from the header ("" when the file has no header yet)
  std::vector<CaseResult> cases;   ///< in file order, duplicates (by key) removed
  std::size_t complete_bytes = 0;  ///< length of the file up to its last complete line
  std::size_t torn_bytes = 0;      ///< bytes after that (a torn last line; 0 normally)
};

class Journal {
 public:
  /// Creates the journal (parent folders, the header line, fsync of the file and of its
  /// folder) or opens an existing one for appending. An existing journal written for
  /// another config_hash is refused (InputError naming both hashes and the file); a torn
  /// last line is cut off (ftruncate + fsync). The file is locked (flock) while open: a
  /// second writer of the same journal is refused. I/O failures are std::runtime_error.
  static Journal open(const std::filesystem::path& path, const std::string& config_hash);

  /// Reads a journal without changing it (a torn last line is ignored) and checks its
  /// config hash; InputError for another hash, a missing file or a corrupt line.
  static std::vector<CaseResult> read(const std::filesystem::path& path,
                                      const std::string& expected_hash);

  /// Reads a journal without changing it or checking its hash (status, merge).
  static JournalContents load(const std::filesystem::path& path);

  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&& other) noexcept;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  ~Journal();

  /// Records a finished case: one line, one write(), fsync'd before returning. A case
  /// already recorded (same key) with the same result (all but wall_s and threads) is not
  /// written again: returns false. One with a different result is an InputError.
  bool append(const CaseResult& result);

  /// The cases read when opening plus those appended since, in that order.
  const std::vector<CaseResult>& cases() const { return cases_; }
  /// Whether a case with this key (Case::key()) is recorded; its result, or null.
  const CaseResult* find(const std::string& key) const;

  const std::filesystem::path& path() const { return path_; }
  const std::string& config_hash() const { return config_hash_; }
  /// Bytes of a torn last line that open() cut off (0 normally).
  std::size_t dropped_bytes() const { return dropped_bytes_; }

 private:
  Journal(std::filesystem::path path, std::string config_hash, int fd);

  std::filesystem::path path_;
  std::string config_hash_;
  int fd_ = -1;
  std::vector<CaseResult> cases_;
  std::map<std::string, std::size_t> by_key_;  // key -> index in cases_
  std::size_t size_ = 0;                       // bytes of complete lines in the file
  std::size_t dropped_bytes_ = 0;
};

/// The header line of a journal for config_hash (with its '\n').
std::string journal_header_line(const std::string& config_hash);
/// The line recording one case (with its '\n').
std::string journal_case_line(const CaseResult& result);

}  // namespace sagmill::sweep
